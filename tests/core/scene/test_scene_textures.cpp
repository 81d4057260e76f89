// Textures in scenes (docs/algorithms.md §7.8, docs/scene-format.md "Textures"): a JSON material's texture entries,
// an OBJ's texture coordinates and map_Kd, and a glTF material's base colour and metallic-roughness textures baked
// into trc's diffuse, specular and alpha; bad texture input is one line naming the file and the key.
#include "brdf/ggx.h"
#include "brdf/material_table.h"
#include "core/image/image.h"
#include "core/render/accel.h"
#include "core/render/emitters.h"
#include "core/render/shading.h"
#include "core/util/error.h"
#include "core/util/rng.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/png_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

namespace {

/// A 2 x 1 RGB PNG: a red-ish texel on the left, a blue-ish one on the right.
std::string twoTexelPng() { return test::pngBytes(2, 1, 3, {200, 40, 10, 20, 60, 180}); }

/// The camera looks down -z at a unit quad in z = 0 lit by a point light; `material` is its JSON entry.
std::string quadScene(const nlohmann::json &material) {
    nlohmann::json j = {{"camera", {{"resolution", {16, 16}}, {"fov", 40}, {"keys", {{{"frame", 0}, {"eye", {0.5, 0.5, 2}}, {"target", {0.5, 0.5, 0}}, {"up", {0, 1, 0}}}}}}},
                        {"materials", {{"m", material}}},
                        {"objects", {{{"name", "quad"}, {"material", "m"}, {"quad", {{"origin", {0, 0, 0}}, {"edge_u", {1, 0, 0}}, {"edge_v", {0, 1, 0}}}}}}},
                        {"lights", {{{"type", "point"}, {"position", {0.5, 0.5, 1}}, {"intensity", {1, 1, 1}}}}}};
    return j.dump();
}

/// The BSDF of the scene's first object at texture coordinates uv, seen from above.
const Bsdf *bsdfAt(const Scene &s, const Point2f &uv, PointBsdf &holder) {
    const Material &m = s.materials[size_t(s.objects[0].materialOf(0))];
    holder.bind(m.bsdf.get(), m.textured.get(), uv);
    return holder.get();
}

std::string errorOf(const std::function<void()> &f) {
    try {
        f();
    } catch (const InputError &e) {
        return e.what();
    }
    return "";
}

/// A glTF unit quad `name` in z = 0 with texture coordinates (0, 0) to (1, 1) and material 0, a camera and a point light.
test::GltfBuilder texturedQuad(const std::string &name) {
    test::GltfBuilder g;
    const int pos = g.vec3(test::unitQuad());
    const int uv = g.accessor(std::vector<float>{0, 0, 1, 0, 1, 1, 0, 1}, test::kFloat, "VEC2", 4);
    const int idx = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, test::kU16, "SCALAR", 6);
    g.j["meshes"].push_back({{"primitives", {{{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}, {"indices", idx}, {"material", 0}}}}});
    g.node({{"name", name}, {"mesh", 0}});
    g.camera();
    g.j["extensionsUsed"] = {"KHR_lights_punctual"};
    g.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 1.0}}};
    g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {0, 0, 2}}});
    return g;
}

Color3f srgb(int r, int g, int b) { return Color3f(srgbToLinear(r / 255.0f), srgbToLinear(g / 255.0f), srgbToLinear(b / 255.0f)); }

/// A 2 x 2 RGB PNG of four colours: top left, top right, bottom left, bottom right.
const unsigned char kFour[4][3] = {{200, 40, 10}, {20, 180, 60}, {30, 60, 200}, {240, 240, 240}};
std::string fourTexelPng() {
    std::vector<unsigned char> bytes;
    for (const auto &c : kFour) bytes.insert(bytes.end(), c, c + 3);
    return test::pngBytes(2, 2, 3, bytes);
}
Color3f four(int x, int y) {
    const unsigned char *c = kFour[2 * y + x];
    return srgb(c[0], c[1], c[2]);
}

/// The texturedQuad's glTF file with one nearest, clamped 2 x 2 texture (fourTexelPng) and material 0 = `material`.
std::string fourTexelGltf(const test::TempDir &dir, test::GltfBuilder g, const nlohmann::json &material, const std::string &name) {
    test::writeFile(dir.file("four.png"), fourTexelPng());
    g.j["images"] = {{{"uri", "four.png"}}};
    g.j["samplers"] = {{{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}};
    g.j["textures"] = {{{"source", 0}, {"sampler", 0}}};
    g.j["materials"] = {material};
    return test::writeFile(dir.file(name), g.text());
}

/// A dielectric (metallic 0) glTF material whose base colour is texture 0 with `textureInfo`'s extra keys.
nlohmann::json baseColourMaterial(const nlohmann::json &textureInfo) {
    nlohmann::json info = textureInfo;
    info["index"] = 0;
    return {{"pbrMetallicRoughness", {{"metallicFactor", 0}, {"roughnessFactor", 1}, {"baseColorTexture", info}}}};
}

nlohmann::json textureTransform(const nlohmann::json &t) { return {{"extensions", {{"KHR_texture_transform", t}}}}; }

/// The GGX diffuse reflectance of the scene's first object at texture coordinates uv.
Color3f diffuseAt(const Scene &s, const Point2f &uv) {
    PointBsdf h;
    const auto *ggx = dynamic_cast<const GGX *>(bsdfAt(s, uv, h));
    REQUIRE(ggx);
    return ggx->diffuseReflectance();
}

} // namespace

TEST_CASE("a JSON material's texture entry: the texel's sRGB-decoded value times the scale, per point", "[texture][scene]") {
    test::TempDir dir;
    test::writeFile(dir.file("albedo.png"), twoTexelPng());
    const std::string path = test::writeFile(dir.file("s.json"), quadScene({{"type", "diffuse"}, {"albedo", {{"texture", "albedo.png"}, {"scale", {0.5, 1, 1}}, {"filter", "nearest"}}}}));
    const Scene s = loadScene(path);
    const Material &m = s.materials[0];
    REQUIRE(m.textured);
    PointBsdf h;
    CHECK(bsdfAt(s, Point2f(0.25f, 0.5f), h)->diffuseReflectance().isApprox(srgb(200, 40, 10) * Color3f(0.5f, 1, 1)));
    CHECK(bsdfAt(s, Point2f(0.75f, 0.5f), h)->diffuseReflectance().isApprox(srgb(20, 60, 180) * Color3f(0.5f, 1, 1)));
    // The planning BSDF holds the brightest texel per channel.
    CHECK(m.bsdf->diffuseReflectance().isApprox(Color3f(srgb(200, 60, 180) * Color3f(0.5f, 1, 1))));

    // "encoding": "linear" reads the bytes as they are.
    const Scene lin = loadScene(test::writeFile(dir.file("l.json"), quadScene({{"type", "diffuse"}, {"albedo", {{"texture", "albedo.png"}, {"encoding", "linear"}, {"filter", "nearest"}}}})));
    CHECK(bsdfAt(lin, Point2f(0.25f, 0.5f), h)->diffuseReflectance().isApprox(Color3f(200, 40, 10) / 255.0f));

    // The quad's texture coordinates run along its edges: a hit at x = 0.8 reads the right texel.
    const Accel accel(s);
    Hit hit;
    REQUIRE(accel.intersect(Ray(Point3f(0.8f, 0.3f, 1), Vector3f(0, 0, -1)), hit));
    CHECK(hit.uv.x() == Approx(0.8f));
    CHECK(hit.uv.y() == Approx(0.3f));
    const ShadingPoint sp = makeShadingPoint(s, hit, Vector3f(0, 0, 1));
    CHECK(sp.bsdf->diffuseReflectance().isApprox(srgb(20, 60, 180) * Color3f(0.5f, 1, 1)));
}

TEST_CASE("a scene's content hash covers its texture files", "[texture][scene]") {
    test::TempDir dir;
    test::writeFile(dir.file("albedo.png"), twoTexelPng());
    const std::string path = test::writeFile(dir.file("s.json"), quadScene({{"type", "diffuse"}, {"albedo", {{"texture", "albedo.png"}}}}));
    const uint64_t before = loadScene(path).contentHash;
    test::writeFile(dir.file("albedo.png"), test::pngBytes(2, 1, 3, {201, 40, 10, 20, 60, 180}));
    CHECK(loadScene(path).contentHash != before);
}

TEST_CASE("texture bad input: a missing file, an unknown wrap mode, a texture that is not an image", "[texture][scene][bad-input]") {
    test::TempDir dir;
    test::writeFile(dir.file("junk.png"), "not a png");
    const std::string missing = test::writeFile(dir.file("a.json"), quadScene({{"type", "diffuse"}, {"albedo", {{"texture", "nope.png"}}}}));
    std::string e = errorOf([&] { loadScene(missing); });
    INFO(e);
    CHECK(e.rfind(missing + ": materials.m.albedo.texture: ", 0) == 0);
    CHECK(e.find("nope.png") != std::string::npos);
    CHECK(e.find('\n') == std::string::npos);

    const std::string wrap = test::writeFile(dir.file("b.json"), quadScene({{"type", "diffuse"}, {"albedo", {{"texture", "junk.png"}, {"wrap", "spiral"}}}}));
    e = errorOf([&] { loadScene(wrap); });
    CHECK(e.rfind(wrap + ": materials.m.albedo.wrap: unknown texture wrap mode 'spiral'", 0) == 0);

    const std::string junk = test::writeFile(dir.file("c.json"), quadScene({{"type", "ggx"}, {"alpha", {{"texture", "junk.png"}}}}));
    e = errorOf([&] { loadScene(junk); });
    CHECK(e.rfind(junk + ": materials.m.alpha.texture: ", 0) == 0);
    CHECK(e.find('\n') == std::string::npos);
}

TEST_CASE("an OpenEXR texture entry reads its floats as they are, and an explicit sRGB encoding of one is refused", "[texture][scene][exr]") {
    test::TempDir dir;
    Image img(2, 1);
    img.at(0, 0) = Color3f(0.2f, 1.5f, 0.05f);
    img.at(1, 0) = Color3f(0.9f, 0.4f, 0.3f);
    writeExr(img, dir.file("albedo.exr"));
    // A colour parameter's default encoding (sRGB) does not apply to EXR's linear values.
    const Scene s = loadScene(test::writeFile(dir.file("a.json"), quadScene({{"type", "diffuse"}, {"albedo", {{"texture", "albedo.exr"}, {"filter", "nearest"}}}})));
    PointBsdf h;
    CHECK((bsdfAt(s, Point2f(0.25f, 0.5f), h)->diffuseReflectance() == img.at(0, 0)).all());
    CHECK((bsdfAt(s, Point2f(0.75f, 0.5f), h)->diffuseReflectance() == img.at(1, 0)).all());
    const std::string srgbExr = test::writeFile(dir.file("b.json"), quadScene({{"type", "diffuse"}, {"albedo", {{"texture", "albedo.exr"}, {"encoding", "srgb"}}}}));
    const std::string e = errorOf([&] { loadScene(srgbExr); });
    INFO(e);
    CHECK(e.rfind(srgbExr + ": materials.m.albedo.encoding: an OpenEXR texture holds linear values", 0) == 0);
    CHECK(e.find('\n') == std::string::npos);
}

TEST_CASE("OBJ: texture coordinates with v flipped to trc's convention, and map_Kd scaling Kd", "[texture][obj]") {
    test::TempDir dir;
    test::writeFile(dir.file("albedo.png"), twoTexelPng());
    test::writeFile(dir.file("m.mtl"), "newmtl tex\nKd 0.5 0.5 0.5\nmap_Kd albedo.png\n");
    const std::string obj = test::writeFile(dir.file("q.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nusemtl tex\nf 1/1 2/2 3/3\n");
    const ObjMesh mesh = loadObj(obj);
    REQUIRE(mesh.mesh.uvs.size() == 3);
    CHECK(mesh.mesh.uvs[0].isApprox(Point2f(0, 1))); // OBJ's (0, 0) is the image's bottom-left corner
    CHECK(mesh.mesh.uvs[2].isApprox(Point2f(1, 0)));
    REQUIRE(mesh.mtlMaterials.size() == 1);
    const Material &m = mesh.mtlMaterials[0];
    REQUIRE(m.textured);
    BsdfStorage st;
    const Bsdf *b = m.textured->at(Point2f(0.75f, 0.5f), st); // the right texel's centre
    CHECK(b->diffuseReflectance().isApprox(srgb(20, 60, 180) * 0.5f, 1e-3f));
    b->~Bsdf();

    test::writeFile(dir.file("bad.mtl"), "newmtl tex\nKd 1 1 1\nmap_Kd missing.png\n");
    const std::string bad = test::writeFile(dir.file("b.obj"), "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl tex\nf 1 2 3\n");
    const std::string e = errorOf([&] { loadObj(bad); });
    CHECK(e.rfind(bad + ": ", 0) == 0);
    CHECK(e.find("missing.png") != std::string::npos);
}

TEST_CASE("glTF: base colour and metallic-roughness textures bake into diffuse, specular and alpha per texel (§7.6)", "[texture][gltf]") {
    test::TempDir dir;
    test::GltfBuilder g = texturedQuad("quad");
    test::writeFile(dir.file("base.png"), twoTexelPng());
    // Metallic-roughness: G = roughness, B = metallic. Left: rough 0.8 dielectric; right: smooth-ish metal.
    test::writeFile(dir.file("mr.png"), test::pngBytes(2, 1, 3, {0, 204, 0, 0, 102, 255}));
    g.j["images"] = {{{"uri", "base.png"}}, {{"uri", "mr.png"}}};
    g.j["samplers"] = {{{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}};
    g.j["textures"] = {{{"source", 0}, {"sampler", 0}}, {{"source", 1}, {"sampler", 0}}};
    g.j["materials"] = {{{"pbrMetallicRoughness",
                          {{"baseColorFactor", {1, 0.5, 1, 1}}, {"metallicFactor", 1}, {"roughnessFactor", 1}, {"baseColorTexture", {{"index", 0}}},
                           {"metallicRoughnessTexture", {{"index", 1}}}}}}};
    const Scene s = loadScene(test::writeFile(dir.file("t.gltf"), g.text()));
    const Material &m = s.materials[size_t(s.objects[0].materialOf(0))];
    REQUIRE(m.textured);
    struct Texel {
        float u;
        Color3f base;
        float metallic, roughness;
    };
    const Texel texels[] = {{0.25f, srgb(200, 40, 10) * Color3f(1, 0.5f, 1), 0.0f, 0.8f}, {0.75f, srgb(20, 60, 180) * Color3f(1, 0.5f, 1), 1.0f, 0.4f}};
    for (const Texel &t : texels) {
        PointBsdf h;
        h.bind(m.bsdf.get(), m.textured.get(), Point2f(t.u, 0.5f));
        const auto *ggx = dynamic_cast<const GGX *>(h.get());
        REQUIRE(ggx);
        // diffuse = base (1 - metallic), specular = 0.04 (1 - metallic) + base metallic, alpha = roughness^2.
        CHECK(ggx->diffuseReflectance().isApprox(t.base * (1 - t.metallic), 1e-3f));
        CHECK(ggx->specularReflectance().isApprox(Color3f::Constant(0.04f * (1 - t.metallic)) + t.base * t.metallic, 1e-3f));
        CHECK(ggx->alpha() == Approx(t.roughness * t.roughness).epsilon(1e-2));
    }

    g.j["images"][1]["uri"] = "gone.png";
    const std::string bad = test::writeFile(dir.file("bad.gltf"), g.text());
    const std::string e = errorOf([&] { loadScene(bad); });
    INFO(e);
    CHECK(e.rfind(bad + ": /images/1/uri: cannot open", 0) == 0);
}

TEST_CASE("a textured emitter emits its texel's radiance, at a hit and at a point light sampling picks", "[texture][emitter]") {
    test::TempDir dir;
    test::writeFile(dir.file("lamp.png"), test::pngBytes(2, 1, 3, {255, 255, 255, 0, 0, 0}));
    nlohmann::json j = nlohmann::json::parse(quadScene({{"type", "emitter"}, {"radiance", {{"texture", "lamp.png"}, {"scale", {4, 2, 1}}, {"filter", "nearest"}, {"wrap", "clamp"}}}}));
    const Scene s = loadScene(test::writeFile(dir.file("e.json"), j.dump()));
    const Accel accel(s);
    Hit hit;
    // The quad faces +z (edge_u x edge_v); u < 0.5 is the white texel, u > 0.5 the black one.
    REQUIRE(accel.intersect(Ray(Point3f(0.2f, 0.5f, 1), Vector3f(0, 0, -1)), hit));
    CHECK(emitted(makeShadingPoint(s, hit, Vector3f(0, 0, 1))).isApprox(Color3f(4, 2, 1)));
    REQUIRE(accel.intersect(Ray(Point3f(0.8f, 0.5f, 1), Vector3f(0, 0, -1)), hit));
    CHECK(emitted(makeShadingPoint(s, hit, Vector3f(0, 0, 1))).isZero());

    const Emitters emitters(accel);
    PCG32 rng(3, 5);
    int lit = 0;
    for (int k = 0; k < 400; ++k) {
        const EmitterSample es = emitters.sampleArea(rng.nextFloat(), Point2f(rng.nextFloat(), rng.nextFloat()));
        const bool white = es.p.x() < 0.5f;
        CHECK(es.radiance.isApprox(white ? Color3f(4, 2, 1) : Color3f(Color3f::Zero())));
        lit += white;
    }
    CHECK(lit > 150);
    CHECK(lit < 250);
}

TEST_CASE("glTF alpha MASK cuts the surface out where base colour alpha is below alphaCutoff, for every ray", "[texture][gltf][cutout]") {
    test::TempDir dir;
    test::GltfBuilder g = texturedQuad("leaf");
    // Alpha 255 on the left texel, 100 on the right: with the factor 0.8, coverage 0.8 and 0.31 against the cutoff 0.4.
    test::writeFile(dir.file("leaf.png"), test::pngBytes(2, 1, 4, {50, 200, 50, 255, 50, 200, 50, 100}));
    g.j["images"] = {{{"uri", "leaf.png"}}};
    g.j["samplers"] = {{{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}};
    g.j["textures"] = {{{"source", 0}, {"sampler", 0}}};
    g.j["materials"] = {{{"alphaMode", "MASK"}, {"alphaCutoff", 0.4}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.8}}, {"baseColorTexture", {{"index", 0}}}}}}};
    const Scene s = loadScene(test::writeFile(dir.file("m.gltf"), g.text()));
    const Accel accel(s);
    Hit hit;
    const Ray kept(Point3f(0.25f, 0.5f, 1), Vector3f(0, 0, -1)), cut(Point3f(0.75f, 0.5f, 1), Vector3f(0, 0, -1));
    CHECK(accel.intersect(kept, hit));
    CHECK(accel.occluded(kept));
    CHECK_FALSE(accel.intersect(cut, hit));
    CHECK_FALSE(accel.occluded(cut));

    // OPAQUE (the default) keeps the whole quad.
    g.j["materials"][0].erase("alphaMode");
    const Scene opaque = loadScene(test::writeFile(dir.file("o.gltf"), g.text()));
    CHECK(Accel(opaque).intersect(cut, hit));
}

TEST_CASE("a JSON cut-out: a coverage below the cutoff removes an emitter, which then lights nothing", "[texture][cutout]") {
    test::TempDir dir;
    test::writeFile(dir.file("lamp.png"), test::pngBytes(2, 1, 4, {255, 255, 255, 255, 255, 255, 255, 0}));
    const Scene s = loadScene(test::writeFile(
        dir.file("c.json"), quadScene({{"type", "emitter"}, {"radiance", {1, 1, 1}}, {"cutout", {{"texture", "lamp.png"}, {"filter", "nearest"}, {"wrap", "clamp"}}}})));
    const Accel accel(s);
    Hit hit;
    CHECK(accel.intersect(Ray(Point3f(0.25f, 0.5f, 1), Vector3f(0, 0, -1)), hit));
    CHECK_FALSE(accel.intersect(Ray(Point3f(0.75f, 0.5f, 1), Vector3f(0, 0, -1)), hit));
    const Emitters emitters(accel);
    PCG32 rng(1, 2);
    for (int k = 0; k < 200; ++k) {
        const EmitterSample es = emitters.sampleArea(rng.nextFloat(), Point2f(rng.nextFloat(), rng.nextFloat()));
        CHECK(es.radiance.isApprox(es.p.x() < 0.5f ? Color3f(Color3f::Ones()) : Color3f(Color3f::Zero())));
    }
    const std::string bad = test::writeFile(dir.file("b.json"), quadScene({{"type", "diffuse"}, {"cutout", {{"texture", "lamp.png"}, {"cutoff", 2}}}}));
    const std::string e = errorOf([&] { loadScene(bad); });
    CHECK(e.rfind(bad + ": materials.m.cutout.cutoff: must be in [0, 1]", 0) == 0);
}

TEST_CASE("a normal map tilts the shading normal in the frame of the u tangent, glTF and JSON alike", "[texture][normal-map]") {
    test::TempDir dir;
    // One texel: tangent-space (x, y, z) = (sin 30, 0, cos 30) stored as (n + 1) / 2 in linear bytes.
    const float sx = 0.5f, cz = std::sqrt(0.75f);
    auto byte = [](float v) { return (unsigned char)std::lround((v + 1.0f) * 0.5f * 255.0f); };
    test::writeFile(dir.file("n.png"), test::pngBytes(1, 1, 3, {byte(sx), byte(0), byte(cz)}));
    // The quad's u runs along +y here (edge_u), so the normal tilts from +z toward +y.
    nlohmann::json j = nlohmann::json::parse(quadScene({{"type", "diffuse"}, {"normal_map", {{"texture", "n.png"}}}}));
    j["objects"][0]["quad"] = {{"origin", {1, 0, 0}}, {"edge_u", {0, 1, 0}}, {"edge_v", {-1, 0, 0}}};
    const Scene s = loadScene(test::writeFile(dir.file("nm.json"), j.dump()));
    const Accel accel(s);
    Hit hit;
    REQUIRE(accel.intersect(Ray(Point3f(0.5f, 0.5f, 1), Vector3f(0, 0, -1)), hit));
    const ShadingPoint sp = makeShadingPoint(s, hit, Vector3f(0, 0, 1));
    INFO(sp.frame.n.transpose());
    CHECK(sp.frame.n.isApprox(Normal3f(0, sx, cz), 1e-2f));
    CHECK(sp.ng.isApprox(Normal3f(0, 0, 1)));
    // Scale 0 flattens the map's tilt: the normal is the surface's.
    j["materials"]["m"]["normal_map"]["scale"] = 0;
    const Scene flat = loadScene(test::writeFile(dir.file("flat.json"), j.dump()));
    const Accel a2(flat);
    REQUIRE(a2.intersect(Ray(Point3f(0.5f, 0.5f, 1), Vector3f(0, 0, -1)), hit));
    CHECK(makeShadingPoint(flat, hit, Vector3f(0, 0, 1)).frame.n.isApprox(Normal3f(0, 0, 1), 1e-5f));
}

TEST_CASE("packets of rays pass the same cut-out holes single rays pass", "[texture][cutout][packets]") {
    test::TempDir dir;
    test::writeFile(dir.file("holes.png"), test::pngBytes(2, 2, 4, {255, 255, 255, 255, 255, 255, 255, 0, 255, 255, 255, 0, 255, 255, 255, 255}));
    const Scene s = loadScene(
        test::writeFile(dir.file("c.json"), quadScene({{"type", "diffuse"}, {"cutout", {{"texture", "holes.png"}, {"filter", "nearest"}, {"wrap", "clamp"}}}})));
    Accel accel(s);
    // A 10 x 10 grid of rays down through the unit quad, none on a texel edge: two of its four texels are holes.
    std::vector<Ray> rays;
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j) rays.emplace_back(Point3f((float(i) + 0.5f) / 10.0f, (float(j) + 0.5f) / 10.0f, 1.0f), Vector3f(0, 0, -1), 2.0f);
    for (int width : {4, 8, 16}) {
        INFO("width " << width);
        accel.setPacketWidth(width);
        std::vector<Hit> hits(rays.size());
        std::vector<uint8_t> found(rays.size()), blocked(rays.size());
        accel.intersect(rays.data(), rays.size(), hits.data(), found.data());
        accel.occluded(rays.data(), rays.size(), sizeof(Ray), blocked.data());
        size_t holes = 0;
        for (size_t k = 0; k < rays.size(); ++k) {
            Hit hit;
            CHECK(bool(found[k]) == accel.intersect(rays[k], hit));
            CHECK(bool(blocked[k]) == accel.occluded(rays[k]));
            holes += !found[k];
        }
        CHECK(holes == 50); // the grid's rays over the two hole texels: 2 x 5 x 5
    }
}

TEST_CASE("glTF KHR_texture_transform: the base colour is the texel the hand-computed uv' = T R S uv falls in", "[texture][gltf][transform]") {
    test::TempDir dir;
    test::GltfBuilder g = texturedQuad("quad");
    g.j["extensionsUsed"] = {"KHR_lights_punctual", "KHR_texture_transform"};
    g.j["extensionsRequired"] = {"KHR_texture_transform"};
    // A quarter turn after offset (0, 1): uv' = (v, 1 - u) (docs/algorithms.md §7.8: counter-clockwise in v-down uv).
    const double quarter = 1.5707963267948966;
    const Scene s = loadScene(fourTexelGltf(dir, g, baseColourMaterial(textureTransform({{"offset", {0, 1}}, {"rotation", quarter}})), "r.gltf"));
    // (0.25, 0.25) -> (0.25, 0.75): bottom left; (0.75, 0.25) -> (0.25, 0.25): top left; (0.75, 0.75) -> (0.75, 0.25): top right.
    CHECK(diffuseAt(s, {0.25f, 0.25f}).isApprox(four(0, 1), 1e-4f));
    CHECK(diffuseAt(s, {0.75f, 0.25f}).isApprox(four(0, 0), 1e-4f));
    CHECK(diffuseAt(s, {0.75f, 0.75f}).isApprox(four(1, 0), 1e-4f));
    CHECK(diffuseAt(s, {0.25f, 0.75f}).isApprox(four(1, 1), 1e-4f));
    // Scale (0.5, 1) then offset (0.5, 0): u' = u / 2 + 1/2, so all of u reads the right column.
    const Scene half = loadScene(fourTexelGltf(dir, g, baseColourMaterial(textureTransform({{"offset", {0.5, 0}}, {"scale", {0.5, 1}}})), "s.gltf"));
    CHECK(diffuseAt(half, {0.1f, 0.25f}).isApprox(four(1, 0), 1e-4f));
    CHECK(diffuseAt(half, {0.9f, 0.75f}).isApprox(four(1, 1), 1e-4f));
    for (const std::string &w : half.warnings) CHECK(w.find("KHR_texture_transform") == std::string::npos);
}

TEST_CASE("glTF KHR_texture_transform per slot: metallic-roughness with its own transform bakes exactly at the base colour's texels", "[texture][gltf][transform]") {
    test::TempDir dir;
    test::GltfBuilder g = texturedQuad("quad");
    test::writeFile(dir.file("four.png"), fourTexelPng());
    // Metallic (blue) 0 in the left column, 1 in the right; read through offset (0.5, 0), repeating.
    test::writeFile(dir.file("mr.png"), test::pngBytes(2, 2, 3, {0, 255, 0, 0, 255, 255, 0, 255, 0, 0, 255, 255}));
    g.j["images"] = {{{"uri", "four.png"}}, {{"uri", "mr.png"}}};
    g.j["samplers"] = {{{"magFilter", 9728}, {"wrapS", 10497}, {"wrapT", 10497}}};
    g.j["textures"] = {{{"source", 0}, {"sampler", 0}}, {{"source", 1}, {"sampler", 0}}};
    nlohmann::json mr = textureTransform({{"offset", {0.5, 0}}});
    mr["index"] = 1;
    g.j["materials"] = {{{"name", "mixed"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicRoughnessTexture", mr}}}}};
    const Scene s = loadScene(test::writeFile(dir.file("mr.gltf"), g.text()));
    // At u = 0.25 the metallic-roughness texture is read at u' = 0.75: metal, no diffuse, specular = base colour.
    // At u = 0.75 it is read at 1.25, which repeats to 0.25: dielectric, diffuse = base colour.
    PointBsdf h;
    const auto *left = dynamic_cast<const GGX *>(bsdfAt(s, {0.25f, 0.25f}, h));
    REQUIRE(left);
    CHECK(left->diffuseReflectance().isZero(1e-5f));
    CHECK(left->specularReflectance().isApprox(four(0, 0), 1e-4f));
    CHECK(diffuseAt(s, {0.75f, 0.75f}).isApprox(four(1, 1), 1e-4f));
    // The bake's approximation between the base colour's periods is said once, naming the material's path.
    size_t said = 0;
    for (const std::string &w : s.warnings) said += w.find("/materials/0/pbrMetallicRoughness: the base colour and metallic-roughness textures' KHR_texture_transform differ") != std::string::npos;
    CHECK(said == 1);
}

TEST_CASE("glTF KHR_texture_transform on a normal map: the tangent follows the image's transformed u axis", "[texture][gltf][transform][normal-map]") {
    test::TempDir dir;
    // One texel: tangent-space (sin 30, 0, cos 30), a tilt toward the image's +u.
    const float sx = 0.5f, cz = std::sqrt(0.75f);
    auto byte = [](float v) { return (unsigned char)std::lround((v + 1.0f) * 0.5f * 255.0f); };
    test::writeFile(dir.file("n.png"), test::pngBytes(1, 1, 3, {byte(sx), byte(0), byte(cz)}));
    test::GltfBuilder g = texturedQuad("quad");
    g.j["images"] = {{{"uri", "n.png"}}};
    g.j["textures"] = {{{"source", 0}}};
    auto normalAt = [&](const nlohmann::json &info, const std::string &name) {
        g.j["materials"] = {{{"normalTexture", info}}};
        const Scene s = loadScene(test::writeFile(dir.file(name), g.text()));
        const Accel accel(s);
        Hit hit;
        REQUIRE(accel.intersect(Ray(Point3f(0.5f, 0.5f, 1), Vector3f(0, 0, -1)), hit));
        return makeShadingPoint(s, hit, Vector3f(0, 0, 1)).frame.n;
    };
    // The quad's u runs along +x: untransformed, the normal tilts toward +x.
    CHECK(normalAt({{"index", 0}}, "plain.gltf").isApprox(Normal3f(sx, 0, cz), 1e-2f));
    // A quarter turn, u' = v (+ offset): the image's u runs along the quad's +y, and so does the tilt.
    nlohmann::json turned = textureTransform({{"offset", {0, 1}}, {"rotation", 1.5707963267948966}});
    turned["index"] = 0;
    CHECK(normalAt(turned, "turned.gltf").isApprox(Normal3f(0, sx, cz), 1e-2f));
}

namespace {

/// texturedQuad with a second texture coordinate set: TEXCOORD_1 mirrors TEXCOORD_0 in u.
test::GltfBuilder twoSetQuad() {
    test::GltfBuilder g = texturedQuad("quad");
    g.j["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = g.accessor(std::vector<float>{1, 0, 0, 0, 0, 1, 1, 1}, test::kFloat, "VEC2", 4);
    return g;
}

} // namespace

TEST_CASE("glTF TEXCOORD_n: a primitive reads the set its material's textures name, the extension's texCoord overriding", "[texture][gltf][texcoord]") {
    test::TempDir dir;
    const test::GltfBuilder g = twoSetQuad();
    const std::vector<Point2f> set1 = {{1, 0}, {0, 0}, {0, 1}, {1, 1}};
    for (const nlohmann::json &info : {nlohmann::json{{"texCoord", 1}}, textureTransform({{"texCoord", 1}})}) {
        INFO(info.dump());
        const Scene s = loadScene(fourTexelGltf(dir, g, baseColourMaterial(info), "set1.gltf"));
        const TriangleMesh &mesh = s.objects[0].mesh;
        REQUIRE(mesh.uvs.size() == 4);
        for (size_t v = 0; v < 4; ++v) CHECK(mesh.uvs[v] == set1[v]);
        // Position (0.25, 0.25) has u = 0.75 in set 1: the right column.
        Hit hit;
        REQUIRE(Accel(s).intersect(Ray(Point3f(0.25f, 0.25f, 1), Vector3f(0, 0, -1)), hit));
        CHECK(diffuseAt(s, hit.uv).isApprox(four(1, 0), 1e-4f));
        CHECK(s.warnings.empty());
    }
    // A base colour on set 1 and a normal map on set 0: set 1 for both, and one warning naming the material.
    nlohmann::json m = baseColourMaterial({{"texCoord", 1}});
    m["name"] = "two-sets";
    m["normalTexture"] = {{"index", 0}};
    const Scene mixed = loadScene(fourTexelGltf(dir, g, m, "mixed.gltf"));
    CHECK(mixed.objects[0].mesh.uvs[0] == set1[0]);
    REQUIRE(mixed.warnings.size() == 1);
    CHECK(mixed.warnings[0].find("/materials/0 ('two-sets')") != std::string::npos);
    CHECK(mixed.warnings[0].find("TEXCOORD_1") != std::string::npos);
}

TEST_CASE("glTF texture bad input: a transform's non-numeric offset or zero scale, a texCoord naming a missing set", "[texture][gltf][bad-input]") {
    test::TempDir dir;
    const test::GltfBuilder g = texturedQuad("quad");
    const std::string slot = "/materials/0/pbrMetallicRoughness/baseColorTexture";
    const std::vector<std::pair<nlohmann::json, std::string>> cases = {
        {textureTransform({{"offset", {"a", 0}}}), slot + "/extensions/KHR_texture_transform/offset/0: expected a finite number"},
        {textureTransform({{"offset", 1}}), slot + "/extensions/KHR_texture_transform/offset: expected an array of two numbers"},
        {textureTransform({{"rotation", "x"}}), slot + "/extensions/KHR_texture_transform/rotation: expected a finite number"},
        {textureTransform({{"scale", {0, 1}}}), slot + "/extensions/KHR_texture_transform/scale: components must be non-zero"},
        {textureTransform({{"texCoord", -1}}), slot + "/extensions/KHR_texture_transform/texCoord: expected an integer >= 0"},
        {textureTransform({{"texCoord", 2}}), slot + "/extensions/KHR_texture_transform/texCoord: names TEXCOORD_2, which /meshes/0/primitives/0/attributes does not have"},
        {{{"texCoord", 3}}, slot + "/texCoord: names TEXCOORD_3"},
    };
    for (const auto &[info, part] : cases) {
        const std::string bad = fourTexelGltf(dir, g, baseColourMaterial(info), "bad.gltf");
        const std::string e = errorOf([&] { loadScene(bad); });
        INFO(info.dump() << ": " << e);
        CHECK(e.rfind(bad + ": " + part, 0) == 0);
        CHECK(e.find('\n') == std::string::npos);
    }
}

TEST_CASE("a JSON texture entry's uv_transform maps uv before the lookup, and a singular one is refused", "[texture][scene][transform]") {
    test::TempDir dir;
    test::writeFile(dir.file("four.png"), fourTexelPng());
    // uv' = (v, 1 - u): the quarter turn of glTF's example, as rows [[a, b, tx], [c, d, ty]].
    const nlohmann::json entry = {{"texture", "four.png"}, {"filter", "nearest"}, {"uv_transform", {{0, 1, 0}, {-1, 0, 1}}}};
    const Scene s = loadScene(test::writeFile(dir.file("t.json"), quadScene({{"type", "diffuse"}, {"albedo", entry}})));
    PointBsdf h;
    CHECK(bsdfAt(s, {0.25f, 0.25f}, h)->diffuseReflectance().isApprox(four(0, 1), 1e-4f));
    CHECK(bsdfAt(s, {0.75f, 0.75f}, h)->diffuseReflectance().isApprox(four(1, 0), 1e-4f));
    nlohmann::json singular = entry;
    singular["uv_transform"] = {{1, 2, 0}, {2, 4, 0}};
    const std::string bad = test::writeFile(dir.file("b.json"), quadScene({{"type", "diffuse"}, {"albedo", singular}}));
    const std::string e = errorOf([&] { loadScene(bad); });
    INFO(e);
    CHECK(e.rfind(bad + ": materials.m.albedo.uv_transform: the 2x2 part", 0) == 0);
}
