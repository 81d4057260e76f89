// trc export: a scene's frame F written as a static trc JSON scene renders the same pt pixels as the
// scene at frame F, for the shipped glTF scene and a shipped JSON scene with motion; bad input writes nothing.
//
// Not bit for bit: the animated original is instanced (rays and hits go through the object transform), the
// export is static (world-space triangles in one BVH), so hit points and normals differ in the last float
// bits, and the scene bounds that scale ray offsets differ too. The pixels must agree to float rounding:
// every channel within 1e-4 relative (+1e-6 absolute) on all but 1% of the pixels, where a path could take
// another turn at a silhouette or a light sample's shadow ray, and the image means within 1e-4. (Measured
// 2026-12-20: no pixel beyond it; the largest relative differences 8.4e-6 (glTF) and 7.6e-6 (JSON).)
// A textured scene's export (EXR textures, OBJ texture coordinates, a textured sphere's placement) is checked the
// same way and, without rendering, point by point: the same hits, texture coordinates and BSDFs along camera rays.
#include "brdf/material_table.h"
#include "core/image/image.h"
#include "core/render/accel.h"
#include "core/render/shading.h"
#include "core/scene/camera.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/png_util.h"
#include "tests/support/run_trc.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace trc;

namespace {

struct Agreement {
    size_t pixels = 0, differing = 0;
    double meanA = 0.0, meanB = 0.0, maxRel = 0.0;
};

Agreement agreement(const Image &a, const Image &b) {
    Agreement g;
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    g.pixels = a.pixels.size();
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        bool differs = false;
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixels[i][c], y = b.pixels[i][c];
            g.meanA += x;
            g.meanB += y;
            const double rel = std::abs(x - y) / (std::max(std::abs(x), std::abs(y)) + 1e-6);
            g.maxRel = std::max(g.maxRel, rel);
            differs = differs || std::abs(x - y) > 1e-4 * std::max(std::abs(x), std::abs(y)) + 1e-6;
        }
        g.differing += differs ? 1 : 0;
    }
    return g;
}

void checkRoundTrip(const std::string &scene, int frame) {
    INFO(scene << " frame " << frame);
    test::TempDir dir;
    const std::string exported = dir.file("export"), a = dir.file("a"), b = dir.file("b");
    const std::string settings = " --mode pt --resolution 32x32 --spp 8 --noise static --seed 3 --quiet";
    const test::Run e = test::runTrc(dir, "export " + scene + " --frame " + std::to_string(frame) + " --out " + exported);
    INFO(scene << " frame " << frame << ": " << e.err);
    REQUIRE(e.status == 0);
    REQUIRE(std::filesystem::is_regular_file(exported + "/scene.json"));
    const test::Run r1 = test::runTrc(dir, "render " + scene + " --frames " + std::to_string(frame) + settings + " --out " + a);
    REQUIRE(r1.status == 0);
    const test::Run r2 = test::runTrc(dir, "render " + exported + "/scene.json --frames 0" + settings + " --out " + b);
    INFO(r2.err);
    REQUIRE(r2.status == 0);
    const Agreement g = agreement(readExr(test::frameExr(a, frame)), readExr(test::frameExr(b, 0)));
    INFO("differing pixels " << g.differing << " of " << g.pixels << ", max relative difference " << g.maxRel << ", means " << g.meanA << " " << g.meanB);
    CHECK(g.meanA > 0.0);
    CHECK(g.differing <= g.pixels / 100);
    CHECK(std::abs(g.meanA - g.meanB) <= 1e-4 * g.meanA);
}

/// A textured JSON scene with motion in `dir` (scene.json): a GGX floor (OBJ with texture coordinates beyond [0, 1]
/// and normals, turning and sliding) with a bilinear sRGB diffuse texture wrapped [repeat, mirror] and a nearest
/// clamped alpha texture; a Phong quad with textured specular and exponent and a normal map; a turning sphere with a
/// mirrored albedo and a cut-out; a textured lamp.
std::string texturedScene(const test::TempDir &dir) {
    std::vector<unsigned char> tiles;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) tiles.insert(tiles.end(), {(unsigned char)(40 + 60 * x), (unsigned char)(30 + 70 * y), (unsigned char)((x + y) % 2 ? 220 : 20)});
    test::writeFile(dir.file("tiles.png"), test::pngBytes(4, 4, 3, tiles));
    test::writeFile(dir.file("rough.png"), test::pngBytes(4, 2, 1, {20, 80, 140, 250, 250, 140, 80, 20}));
    std::vector<unsigned char> holes;
    for (int k = 0; k < 16; ++k) holes.insert(holes.end(), {200, 200, 200, (unsigned char)(k % 3 ? 255 : 30)});
    test::writeFile(dir.file("holes.png"), test::pngBytes(4, 4, 4, holes));
    test::writeFile(dir.file("floor.obj"), "v -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\nvt 0 0\nvt 3 0\nvt 3 2.5\nvt 0 2.5\n"
                                           "vn 0 1 0\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
    const nlohmann::json j = {
        {"frames", 5},
        {"camera", {{"resolution", {32, 32}}, {"fov", 50}, {"keys", {{{"frame", 0}, {"eye", {0, 1.6, 2.6}}, {"target", {0, 0.2, 0}}}}}}},
        {"materials",
         {{"tiles", {{"type", "ggx"},
                     {"diffuse", {{"texture", "tiles.png"}, {"scale", {0.8, 0.9, 1.0}}, {"wrap", {"repeat", "mirror"}}}},
                     {"specular", {0.3, 0.3, 0.3}},
                     {"alpha", {{"texture", "rough.png"}, {"scale", 0.5}, {"wrap", "clamp"}, {"filter", "nearest"}}}}},
          {"shiny", {{"type", "phong"},
                     {"diffuse", {0.2, 0.3, 0.2}},
                     {"specular", {{"texture", "tiles.png"}, {"encoding", "linear"}, {"scale", 0.5}}},
                     {"exponent", {{"texture", "rough.png"}, {"scale", 40}}},
                     {"normal_map", {{"texture", "tiles.png"}, {"scale", 0.5}}}}},
          {"ball", {{"type", "diffuse"},
                    {"albedo", {{"texture", "tiles.png"}, {"wrap", "mirror"}, {"filter", "nearest"}}},
                    {"cutout", {{"texture", "holes.png"}, {"cutoff", 0.4}, {"filter", "nearest"}}}}},
          {"lamp", {{"type", "emitter"}, {"radiance", {{"texture", "tiles.png"}, {"scale", {6, 6, 6}}}}}}}},
        {"objects",
         {{{"name", "floor"}, {"mesh", "floor.obj"}, {"material", "tiles"},
           {"keys", {{{"frame", 0}}, {{"frame", 4}, {"translate", {0.2, 0, -0.1}}, {"rotate", {0, 1, 0, 40}}}}}},
          {{"name", "wall"}, {"quad", {{"origin", {-1, 0, -1}}, {"edge_u", {2, 0, 0}}, {"edge_v", {0, 1.5, 0}}}}, {"material", "shiny"}},
          {{"name", "ball"}, {"sphere", {{"center", {0.1, 0, 0}}, {"radius", 0.35}}}, {"material", "ball"},
           {"keys", {{{"frame", 0}, {"translate", {-0.3, 0.4, 0.2}}}, {{"frame", 4}, {"translate", {0.3, 0.4, 0.2}}, {"rotate", {1, 1, 0, 120}}, {"scale", 1.2}}}}},
          {{"name", "lamp"}, {"quad", {{"origin", {-0.3, 1.8, -0.3}}, {"edge_u", {0, 0, 0.6}}, {"edge_v", {0.6, 0, 0}}}}, {"material", "lamp"}}}},
        {"lights", {{{"type", "point"}, {"position", {0.5, 1.2, 1.0}}, {"intensity", {1, 1, 1}}}}}};
    return test::writeFile(dir.file("scene.json"), j.dump(1));
}

/// A glTF unit quad whose base colour and normal map are the same 4 x 4 texture, each with its textureInfo's extra keys
/// (a KHR_texture_transform), seen by a camera and lit by a point light.
std::string transformedGltf(const test::TempDir &dir, const nlohmann::json &baseInfo, const nlohmann::json &normalInfo, const std::string &name) {
    std::vector<unsigned char> tiles;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) tiles.insert(tiles.end(), {(unsigned char)(40 + 60 * x), (unsigned char)(30 + 70 * y), (unsigned char)((x + y) % 2 ? 220 : 20)});
    test::writeFile(dir.file("tiles.png"), test::pngBytes(4, 4, 3, tiles));
    test::GltfBuilder g;
    const int pos = g.vec3(test::unitQuad());
    const int uv = g.accessor(std::vector<float>{0, 0, 1, 0, 1, 1, 0, 1}, test::kFloat, "VEC2", 4);
    const int idx = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, test::kU16, "SCALAR", 6);
    g.j["meshes"].push_back({{"primitives", {{{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}, {"indices", idx}, {"material", 0}}}}});
    g.node({{"name", "quad"}, {"mesh", 0}});
    g.camera({0.5, 0.5, 1.2});
    g.j["extensionsUsed"] = {"KHR_lights_punctual", "KHR_texture_transform"};
    g.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 2.0}}};
    g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {0.3, 0.6, 1.0}}});
    g.j["images"] = {{{"uri", "tiles.png"}}};
    g.j["textures"] = {{{"source", 0}}};
    nlohmann::json base = baseInfo, normal = normalInfo;
    base["index"] = normal["index"] = 0;
    g.j["materials"] = {{{"name", "tiles"}, {"normalTexture", normal}, {"pbrMetallicRoughness", {{"metallicFactor", 0.3}, {"roughnessFactor", 0.5}, {"baseColorTexture", base}}}}};
    return test::writeFile(dir.file(name), g.text());
}

nlohmann::json transformInfo(const nlohmann::json &t) { return {{"extensions", {{"KHR_texture_transform", t}}}}; }

} // namespace

TEST_CASE("trc export of glTF texture transforms: a shared one goes into vt, differing ones stay in the entries, pixels the same", "[cli][export][texture][transform]") {
    test::TempDir dir;
    const nlohmann::json t = {{"offset", {0.2, 0.1}}, {"rotation", 0.4}, {"scale", {2, 1.5}}};
    const std::string shared = transformedGltf(dir, transformInfo(t), transformInfo(t), "shared.gltf");
    const std::string differing = transformedGltf(dir, transformInfo(t), nlohmann::json::object(), "differing.gltf");
    checkRoundTrip(shared, 0);
    checkRoundTrip(differing, 0);

    const std::string out = dir.file("export");
    REQUIRE(test::runTrc(dir, "export " + shared + " --out " + out).status == 0);
    const nlohmann::json j = nlohmann::json::parse(test::slurp(out + "/scene.json"));
    INFO(j["materials"].dump(1));
    CHECK(j["materials"].dump().find("uv_transform") == std::string::npos);
    // The exported texture coordinates are uv' = T R S uv of the glTF's (0, 0), (1, 0), (1, 1), (0, 1).
    const Scene a = loadScene(shared), b = loadScene(out + "/scene.json");
    const UvTransform map = UvTransform::fromOffsetRotationScale(Vector2f(0.2f, 0.1f), 0.4f, Vector2f(2, 1.5f));
    const TriangleMesh &ma = a.objects[0].mesh, &mb = b.objects[0].mesh;
    REQUIRE(ma.triangles.size() == mb.triangles.size());
    for (size_t tri = 0; tri < ma.triangles.size(); ++tri)
        for (int k = 0; k < 3; ++k) CHECK((map.apply(ma.uvs[size_t(ma.triangles[tri][k])]) - mb.uvs[size_t(mb.triangles[tri][k])]).cwiseAbs().maxCoeff() <= 1e-6f);

    const std::string out2 = dir.file("export2");
    REQUIRE(test::runTrc(dir, "export " + differing + " --out " + out2).status == 0);
    const nlohmann::json k = nlohmann::json::parse(test::slurp(out2 + "/scene.json"))["materials"]["tiles"];
    INFO(k.dump(1));
    CHECK(k["diffuse"].contains("uv_transform"));
    CHECK_FALSE(k["normal_map"].contains("uv_transform"));
}

TEST_CASE("trc export of a textured scene with motion renders the same pt pixels", "[cli][export][texture]") {
    test::TempDir scenes;
    checkRoundTrip(texturedScene(scenes), 3);
}

TEST_CASE("trc export of a textured scene gives the same hits, texture coordinates and BSDFs along camera rays", "[cli][export][texture]") {
    test::TempDir dir;
    const std::string scene = texturedScene(dir), out = dir.file("export");
    const test::Run e = test::runTrc(dir, "export " + scene + " --frame 3 --out " + out);
    INFO(e.err);
    REQUIRE(e.status == 0);
    // The textures are linear float EXR files beside the scene, each written once: tiles.png serves five parameters
    // in two encodings (two textures: sRGB colours and the lamp; linear specular and normal map), rough.png two in one,
    // holes.png the cut-out; the sampler and the factor come along.
    const nlohmann::json j = nlohmann::json::parse(test::slurp(out + "/scene.json"));
    const nlohmann::json &m = j["materials"];
    INFO(m.dump(1));
    CHECK(m["tiles"]["diffuse"]["wrap"] == nlohmann::json({"repeat", "mirror"}));
    CHECK(m["tiles"]["diffuse"]["scale"] == nlohmann::json({0.8f, 0.9f, 1.0f}));
    CHECK(m["tiles"]["alpha"]["filter"] == "nearest");
    CHECK(m["tiles"]["alpha"]["wrap"] == nlohmann::json({"clamp", "clamp"}));
    CHECK(m["tiles"]["alpha"]["scale"] == 0.5);
    CHECK(m["tiles"]["alpha"]["encoding"] == "linear");
    CHECK(m["tiles"]["specular"] == nlohmann::json({0.3f, 0.3f, 0.3f}));
    CHECK(m["ball"]["albedo"]["texture"] == m["tiles"]["diffuse"]["texture"]);
    CHECK(m["shiny"]["exponent"]["texture"] == m["tiles"]["alpha"]["texture"]);
    CHECK(m["shiny"]["specular"]["texture"] != m["tiles"]["diffuse"]["texture"]);
    size_t files = 0;
    for (const auto &f : std::filesystem::directory_iterator(out + "/textures")) files += f.path().extension() == ".exr" ? 1 : 0;
    CHECK(files == 4);
    CHECK(m["shiny"]["normal_map"]["texture"] == m["shiny"]["specular"]["texture"]);
    CHECK(m["shiny"]["normal_map"]["scale"] == 0.5);
    CHECK(m["ball"]["cutout"]["cutoff"] == Approx(0.4));
    CHECK(m["lamp"]["radiance"]["texture"] == m["tiles"]["diffuse"]["texture"]);
    CHECK(test::slurp(out + "/meshes/floor.obj").find("\nvt ") != std::string::npos);

    Scene a = loadScene(scene), b = loadScene(out + "/scene.json");
    Accel accelA(a), accelB(b);
    accelA.setFrame(3.0f);
    accelB.setFrame(0.0f);
    // The floor's texture coordinates: OBJ's v written as 1 - v and read back as 1 - (1 - v), equal to float rounding.
    const TriangleMesh &ma = a.objects[0].mesh, &mb = b.objects[0].mesh;
    REQUIRE(mb.uvs.size() == mb.positions.size());
    REQUIRE(ma.triangles.size() == mb.triangles.size());
    for (size_t t = 0; t < ma.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const Point2f ua = ma.uvs[size_t(ma.triangles[t][k])], ub = mb.uvs[size_t(mb.triangles[t][k])];
            CHECK(ua.x() == ub.x());
            CHECK(std::abs(ua.y() - ub.y()) <= 4e-7f);
        }
    const Camera cam = Camera::lookAt(a.camera.eval(3.0f), a.fov, 24, 24);
    const Vector3f wi = Vector3f(0.3f, 0.8f, 0.5f).normalized();
    std::map<std::string, int> hits;
    for (int py = 0; py < 24; ++py)
        for (int px = 0; px < 24; ++px) {
            const Ray ray = cam.generateRay(float(px) + 0.5f, float(py) + 0.5f);
            Hit ha, hb;
            const bool hitA = accelA.intersect(ray, ha), hitB = accelB.intersect(ray, hb);
            REQUIRE(hitA == hitB);
            if (!hitA) continue;
            const std::string name = a.objects[ha.object].name;
            INFO(name << " at pixel " << px << ", " << py << ": uv " << ha.uv.transpose() << " and " << hb.uv.transpose());
            REQUIRE(name == b.objects[hb.object].name);
            CHECK((ha.uv - hb.uv).cwiseAbs().maxCoeff() <= 2e-5f);
            const ShadingPoint sa = makeShadingPoint(a, ha, -ray.d), sb = makeShadingPoint(b, hb, -ray.d);
            CHECK((sa.frame.n - sb.frame.n).cwiseAbs().maxCoeff() <= 1e-4f); // the wall's normal map
            if (!sa.bsdf.get()) continue; // the lamp
            ++hits[name];
            const Vector3f wo = sa.frame.toLocal(-ray.d), w = sa.frame.toLocal(wi);
            const Color3f fa = sa.bsdf->eval(w, wo), fb = sb.bsdf->eval(w, wo);
            CHECK(((fa - fb).abs() <= 2e-4f * fa.abs().max(fb.abs()) + 1e-6f).all());
            CHECK(((sa.bsdf->diffuseReflectance() - sb.bsdf->diffuseReflectance()).abs() <= 1e-5f).all());
        }
    INFO("hits per object: floor " << hits["floor"] << ", wall " << hits["wall"] << ", ball " << hits["ball"]);
    CHECK(hits["floor"] >= 20);
    CHECK(hits["wall"] >= 20);
    CHECK(hits["ball"] >= 20);
    // The lamp's radiance texture, read by the two scenes at points of its texels.
    const Material &la = a.materials[size_t(a.objects[3].materialOf(0))], &lb = b.materials[size_t(b.objects[3].materialOf(0))];
    for (float u : {0.125f, 0.375f, 0.625f, 0.875f})
        for (float v : {0.3f, 0.8f}) CHECK(((la.radianceAt(Point2f(u, v)) - lb.radianceAt(Point2f(u, v))).abs() <= 1e-5f * la.radianceAt(Point2f(u, v)).abs() + 1e-6f).all());
}

TEST_CASE("trc export of the shipped glTF scene's frame 10 renders the same pt pixels", "[cli][export]") {
    checkRoundTrip(std::string(TRC_SOURCE_DIR) + "/scenes/gltf/glossy-slide.gltf", 10);
}

TEST_CASE("trc export of a JSON scene with motion (sliding-sphere frame 10) renders the same pt pixels", "[cli][export]") {
    checkRoundTrip(std::string(TRC_SOURCE_DIR) + "/scenes/sliding-sphere.json", 10);
}

TEST_CASE("trc export of a scene with moving spot lights (spot-light-box frame 6) renders the same pt pixels", "[cli][export]") {
    checkRoundTrip(std::string(TRC_SOURCE_DIR) + "/tests/scenes/spot-light-box.json", 6);
}

TEST_CASE("trc export refuses bad input with one line, exit status 2, and writes nothing", "[cli][export]") {
    test::TempDir dir;
    const std::string scene = std::string(TRC_SOURCE_DIR) + "/scenes/sliding-sphere.json", out = dir.file("out");
    for (const std::string &args : {"export " + scene + " --frame 30 --out " + out, "export " + scene + " --frame x --out " + out, "export " + scene,
                                    "export " + dir.file("missing.json") + " --out " + out, "export " + scene + " --out " + out + " --bogus 1"}) {
        const test::Run r = test::runTrc(dir, args);
        INFO(args << ": " << r.err);
        CHECK(r.status == 2);
        CHECK(test::lines(r.err) == 1);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}
