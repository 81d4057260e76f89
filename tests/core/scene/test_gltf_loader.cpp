// glTF 2.0 files as scenes (core/scene/gltf_loader.h): world positions through a
// node hierarchy, the three samplers at frame times, the material mapping
// (docs/algorithms.md §7.6), the camera, point lights, glTF inside a JSON scene,
// and bad input: one line naming the file and the JSON path. Every expected
// value is worked out by hand from the file the test writes.
#include "core/util/error.h"
#include "brdf/ggx.h"
#include "brdf/material_table.h"
#include "core/scene/gltf_loader.h"
#include "core/scene/scene.h"
#include "core/scene/camera.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace trc;
using test::GltfBuilder;

namespace {

Scene load(const test::TempDir &dir, const GltfBuilder &g, const SceneOptions &options = {}, const std::string &name = "s.gltf") {
    return loadScene(test::writeFile(dir.file(name), g.text()), options);
}

void checkPoint(const Point3f &p, float x, float y, float z) {
    INFO("(" << p.x() << ", " << p.y() << ", " << p.z() << ") against (" << x << ", " << y << ", " << z << ")");
    CHECK(p.x() == Approx(x).margin(1e-5));
    CHECK(p.y() == Approx(y).margin(1e-5));
    CHECK(p.z() == Approx(z).margin(1e-5));
}

const Object &objectNamed(const Scene &s, const std::string &name) {
    for (const Object &o : s.objects)
        if (o.name == name) return o;
    FAIL("no object " << name);
    return s.objects.front();
}

/// The error message of loading `text` as dir/name; checks it is one line naming the file.
std::string errorFor(const test::TempDir &dir, const std::string &text, const std::string &name = "bad.gltf") {
    const std::string path = test::writeFile(dir.file(name), text);
    try {
        loadScene(path);
    } catch (const InputError &e) {
        const std::string msg = e.what();
        CHECK(msg.find('\n') == std::string::npos);
        CHECK(msg.find(path) != std::string::npos);
        return msg;
    }
    FAIL("the file was accepted: " << text.substr(0, 2000));
    return "";
}

bool contains(const std::string &s, const std::string &part) { return s.find(part) != std::string::npos; }

/// A valid file: one indexed quad (u16) on a root node and a camera.
GltfBuilder quadFile() {
    GltfBuilder g;
    const int pos = g.vec3(test::unitQuad());
    const int idx = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, test::kU16, "SCALAR", 6);
    g.node({{"name", "quad"}, {"mesh", g.mesh(pos, idx)}});
    g.camera();
    g.j["extensionsUsed"] = {"KHR_lights_punctual"};
    g.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 1.0}}};
    g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {0, 0, 2}}});
    return g;
}

/// "animations": one animation of one sampler driving `path` of `node`.
nlohmann::json animation(int in, int out, const std::string &interpolation, int node, const std::string &path) {
    nlohmann::json sampler = {{"input", in}, {"output", out}, {"interpolation", interpolation}};
    nlohmann::json target = {{"node", node}, {"path", path}};
    nlohmann::json channel = {{"sampler", 0}, {"target", target}};
    nlohmann::json a;
    a["samplers"] = nlohmann::json::array({sampler});
    a["channels"] = nlohmann::json::array({channel});
    return nlohmann::json::array({a});
}

/// A file whose node "box" has a translation channel [0, 0, 0] -> [2, 0, 0] (values as given) over `times`.
GltfBuilder animatedFile(const std::string &interpolation, const std::vector<float> &times, const std::vector<float> &values,
                         const std::string &path = "translation") {
    GltfBuilder g = quadFile();
    g.j["nodes"][0]["name"] = "box";
    const int in = g.scalars(times);
    const int out = path == "rotation" ? g.vec4(values) : g.vec3(values);
    g.j["animations"] = animation(in, out, interpolation, 0, path);
    return g;
}

} // namespace

TEST_CASE("glTF: a quad through a parent's TRS and a child's matrix lands at the hand-computed world positions", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g;
    const int pos = g.vec3(test::unitQuad());
    const int nor = g.vec3({0.6f, 0.8f, 0, 0.6f, 0.8f, 0, 0.6f, 0.8f, 0, 0.6f, 0.8f, 0});
    const int idx16 = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, test::kU16, "SCALAR", 6);
    const int idx8 = g.accessor(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, test::kU8, "SCALAR", 6);
    const int idx32 = g.accessor(std::vector<uint32_t>{0, 1, 2, 0, 2, 3}, test::kU32, "SCALAR", 6);
    const int flat = g.vec3({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0}); // the same quad, not indexed
    // child: scale y by 3, then move +5 in z (column-major matrix); parent: scale 2, 90 degrees about z, move (1, 2, 3).
    const int child = g.node({{"name", "child"}, {"mesh", g.mesh(pos, idx16, nor)}, {"matrix", {1, 0, 0, 0, 0, 3, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1}}}, false);
    const double h = std::sqrt(0.5);
    g.node({{"name", "parent"}, {"children", {child}}, {"translation", {1, 2, 3}}, {"rotation", {0, 0, h, h}}, {"scale", {2, 2, 2}}});
    g.node({{"name", "flat"}, {"mesh", g.mesh(flat)}, {"translation", {0, 0, -1}}});
    g.node({{"name", "u8"}, {"mesh", g.mesh(pos, idx8)}});
    g.node({{"name", "u32"}, {"mesh", g.mesh(pos, idx32)}});
    g.camera();
    const Scene s = load(dir, g);

    // (x, y, z) -> child (x, 3y, z + 5) -> scale 2 (2x, 6y, 2z + 10) -> rotate (-6y, 2x, 2z + 10) -> + (1, 2, 3).
    const Object &c = objectNamed(s, "child");
    REQUIRE(c.mesh.positions.size() == 4);
    checkPoint(c.mesh.positions[0], 1, 2, 13);
    checkPoint(c.mesh.positions[1], 1, 4, 13);
    checkPoint(c.mesh.positions[2], -5, 4, 13);
    checkPoint(c.mesh.positions[3], -5, 2, 13);
    CHECK(c.mesh.triangles.size() == 2);
    CHECK(!c.track.animated());
    // Normals by the inverse transpose: (0.6, 0.8, 0) -> (0.6, 0.8/3, 0) -> rotated (-0.8/3, 0.6, 0), normalized.
    REQUIRE(c.mesh.normals.size() == 4);
    const float len = std::sqrt(0.6f * 0.6f + (0.8f / 3) * (0.8f / 3));
    checkPoint(c.mesh.normals[2], -0.8f / 3 / len, 0.6f / len, 0);

    const Object &f = objectNamed(s, "flat");
    REQUIRE(f.mesh.positions.size() == 6);
    CHECK(f.mesh.triangles.size() == 2);
    CHECK(f.mesh.normals.empty()); // no NORMAL: flat shading
    checkPoint(f.mesh.positions[2], 1, 1, -1);
    for (const char *name : {"u8", "u32"}) {
        const Object &o = objectNamed(s, name);
        CHECK(o.mesh.triangles.size() == 2);
        CHECK(o.mesh.triangles[1] == Eigen::Vector3i(0, 2, 3));
    }
    CHECK(s.triangleCount() == 8);
}

TEST_CASE("glTF: a mirroring transform keeps the counter-clockwise side in front", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["nodes"][0]["scale"] = {1, 1, -1}; // det < 0
    const Scene s = load(dir, g);
    const TriangleMesh &m = objectNamed(s, "quad").mesh;
    const Vector3f n = (m.positions[size_t(m.triangles[0][1])] - m.positions[size_t(m.triangles[0][0])])
                           .cross(m.positions[size_t(m.triangles[0][2])] - m.positions[size_t(m.triangles[0][0])]);
    // glTF: under a negative determinant the clockwise side is the front. Its normal, by the inverse transpose, is -z;
    // trc's front is the counter-clockwise side, so the winding is swapped to face -z.
    CHECK(n.z() < 0.0f);
}

TEST_CASE("glTF: frames are floor((t1 - t0) fps) + 1, frame f at t0 + f / fps", "[gltf]") {
    test::TempDir dir;
    const GltfBuilder g = animatedFile("LINEAR", {0.5f, 1.75f}, {0, 0, 0, 2.5f, 0, 0});
    SceneOptions o;
    o.fps = 4;
    const Scene s = load(dir, g, o);
    CHECK(s.frames == 6); // 1.25 s * 4 + 1
    const TransformTrack &t = objectNamed(s, "box").track;
    REQUIRE(t.keys.size() == 6);
    CHECK(t.keys[0].value.translate.x() == Approx(0.0f).margin(1e-6));
    CHECK(t.keys[1].value.translate.x() == Approx(0.5f)); // t = 0.75: a fifth of the way
    CHECK(t.keys[5].value.translate.x() == Approx(2.5f));
    CHECK(load(dir, g, SceneOptions{24.0, ""}).frames == 31);
}

TEST_CASE("glTF: LINEAR translation is halfway at the midpoint, STEP holds the earlier key", "[gltf]") {
    test::TempDir dir;
    SceneOptions o;
    o.fps = 2; // keys at 0 and 1 s: frames at 0, 0.5, 1 s
    const Scene lin = load(dir, animatedFile("LINEAR", {0, 1}, {0, 0, 0, 2, 0, 0}), o);
    REQUIRE(lin.frames == 3);
    const TransformTrack &tl = objectNamed(lin, "box").track;
    REQUIRE(tl.keys.size() == 3);
    checkPoint(tl.keys[1].value.translate, 1, 0, 0);
    CHECK(tl.keys[1].frame == 1.0f);
    const Scene step = load(dir, animatedFile("STEP", {0, 1}, {0, 0, 0, 2, 0, 0}), o);
    const TransformTrack &ts = objectNamed(step, "box").track;
    checkPoint(ts.keys[1].value.translate, 0, 0, 0);
    checkPoint(ts.keys[2].value.translate, 2, 0, 0);
}

TEST_CASE("glTF: CUBICSPLINE is the Hermite curve with tangents scaled by the key interval", "[gltf]") {
    test::TempDir dir;
    SceneOptions o;
    o.fps = 4;
    // Zero tangents: x(s) = 2 (3 s^2 - 2 s^3), s the fraction of the interval; keys at 0 and 1 s, frames every 0.25 s.
    // Output per key: in-tangent, value, out-tangent.
    const Scene zero = load(dir, animatedFile("CUBICSPLINE", {0, 1}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0}), o);
    const TransformTrack &tz = objectNamed(zero, "box").track;
    REQUIRE(tz.keys.size() == 5);
    CHECK(tz.keys[1].value.translate.x() == Approx(2 * (3 * 0.0625 - 2 * 0.015625))); // s = 1/4: 0.3125, not linear's 0.5
    CHECK(tz.keys[2].value.translate.x() == Approx(1.0f));                           // the midpoint
    CHECK(tz.keys[3].value.translate.x() == Approx(2 * (3 * 0.5625 - 2 * 0.421875)));
    // Keys at 0 and 2 s, out-tangent 4 per second at the first key: at t = 0.5 s (s = 1/4),
    // x = 2 (3 s^2 - 2 s^3) + (s^3 - 2 s^2 + s) * 2 s * 4 = 0.3125 + 0.140625 * 8 = 1.4375.
    o.fps = 2;
    const Scene tangent = load(dir, animatedFile("CUBICSPLINE", {0, 2}, {0, 0, 0, 0, 0, 0, 4, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0}), o);
    const TransformTrack &tt = objectNamed(tangent, "box").track;
    REQUIRE(tt.keys.size() == 5);
    CHECK(tt.keys[1].value.translate.x() == Approx(1.4375f));
}

TEST_CASE("glTF: LINEAR rotation is the slerp, 45 degrees halfway from 0 to 90 about y, and STEP holds", "[gltf]") {
    test::TempDir dir;
    SceneOptions o;
    o.fps = 2;
    const float h = std::sqrt(0.5f);
    const std::vector<float> keys = {0, 0, 0, 1, 0, h, 0, h}; // identity, then 90 degrees about +y
    const Scene lin = load(dir, animatedFile("LINEAR", {0, 1}, keys, "rotation"), o);
    const TransformTrack &tl = objectNamed(lin, "box").track;
    REQUIRE(tl.keys.size() == 3);
    const float c = std::cos(kPi / 4);
    checkPoint(tl.keys[1].value.point(Point3f(1, 0, 0)), c, 0, -c); // +x turns toward -z about +y
    checkPoint(tl.keys[2].value.point(Point3f(1, 0, 0)), 0, 0, -1);
    const Scene step = load(dir, animatedFile("STEP", {0, 1}, keys, "rotation"), o);
    checkPoint(objectNamed(step, "box").track.keys[1].value.point(Point3f(1, 0, 0)), 1, 0, 0);
    // CUBICSPLINE with zero tangents, normalized: at the midpoint the same 45 degrees (the Hermite blend is symmetric there).
    const std::vector<float> cubic = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, h, 0, h, 0, 0, 0, 0};
    const Scene cs = load(dir, animatedFile("CUBICSPLINE", {0, 1}, cubic, "rotation"), o);
    checkPoint(objectNamed(cs, "box").track.keys[1].value.point(Point3f(1, 0, 0)), c, 0, -c);
}

TEST_CASE("glTF: an animated child of a static non-uniform parent keeps the static part in its vertices", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = animatedFile("LINEAR", {0, 1}, {0, 0, 0, 2, 0, 0});
    g.j["nodes"][0]["scale"] = {1, 3, 1}; // the animated node's own static scale: baked
    SceneOptions o;
    o.fps = 2;
    const Scene s = load(dir, g, o);
    const Object &b = objectNamed(s, "box");
    checkPoint(b.mesh.positions[2], 1, 3, 0);
    checkPoint(b.track.keys[1].value.point(b.mesh.positions[2]), 2, 3, 0);
    CHECK(b.track.keys[1].value.scale == Approx(1.0f));
}

TEST_CASE("glTF: metallic-roughness becomes ggx with diffuse, specular and alpha by docs/algorithms.md §7.6", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["materials"] = {
        {{"name", "paint"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.6, 0.4, 1}}, {"metallicFactor", 0.25}, {"roughnessFactor", 0.5}}}},
        {{"name", "lamp"}, {"emissiveFactor", {1, 0.5, 0.25}}, {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}}},
        {{"name", "mirror"}, {"pbrMetallicRoughness", {{"roughnessFactor", 0}}}}};
    const int tri = g.vec3({0, 0, 0, 1, 0, 0, 1, 1, 0});
    for (int m = 0; m < 3; ++m) g.node({{"name", "m" + std::to_string(m)}, {"mesh", g.mesh(tri, -1, -1, m)}});
    const Scene s = load(dir, g);
    auto materialOf = [&](const std::string &object) -> const Material & { return s.materials[size_t(objectNamed(s, object).mesh.triangleMaterial[0])]; };
    const Vector3f z(0, 0, 1);

    const Material &paint = materialOf("m0");
    CHECK(paint.name == "paint");
    REQUIRE(paint.type == "ggx");
    const auto *ggx = dynamic_cast<const GGX *>(paint.bsdf.get());
    REQUIRE(ggx);
    CHECK(ggx->alpha() == Approx(0.25f)); // roughness^2
    // diffuse = base (1 - metallic); specular = 0.04 (1 - metallic) + base metallic.
    const Color3f d = ggx->diffuseReflectance();
    CHECK(d[0] == Approx(0.6f));
    CHECK(d[1] == Approx(0.45f));
    CHECK(d[2] == Approx(0.3f));
    // The glossy lobe at normal incidence is specular D G G / 4 = specular / (4 pi alpha^2).
    const Color3f spec = ggx->eval(z, z, BsdfLobe::Glossy) * (4.0f * kPi * 0.25f * 0.25f);
    CHECK(spec[0] == Approx(0.23f));
    CHECK(spec[1] == Approx(0.18f));
    CHECK(spec[2] == Approx(0.13f));

    const Material &lamp = materialOf("m1");
    CHECK(lamp.isEmitter());
    CHECK(lamp.radiance[0] == Approx(4.0f));
    CHECK(lamp.radiance[1] == Approx(2.0f));
    CHECK(lamp.radiance[2] == Approx(1.0f));

    // Roughness 0 gives alpha 0, which ggx does not take: the smallest alpha is 0.001; metallic 1 by default.
    const Material &mirror = materialOf("m2");
    const auto *m2 = dynamic_cast<const GGX *>(mirror.bsdf.get());
    REQUIRE(m2);
    CHECK(m2->alpha() == Approx(1e-3f));
    CHECK(m2->diffuseReflectance().isZero());

    // The quad has no material: glTF's default, base colour 1, metallic 1, roughness 1 -> diffuse 0, specular 1, alpha 1.
    const Material &def = materialOf("quad");
    const auto *dg = dynamic_cast<const GGX *>(def.bsdf.get());
    REQUIRE(dg);
    CHECK(dg->alpha() == Approx(1.0f));
    CHECK(dg->diffuseReflectance().isZero());
    const Color3f ds = dg->eval(z, z, BsdfLobe::Glossy) * (4.0f * kPi);
    CHECK(ds[0] == Approx(1.0f));
}

TEST_CASE("glTF: the camera's eye, target, up and horizontal fov", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    // tan(yfov / 2) = 0.5 and aspect 2: tan(hfov / 2) = 1, hfov = 90 degrees; the image 512 x 256.
    g.j["cameras"][0]["perspective"] = {{"yfov", 2 * std::atan(0.5)}, {"aspectRatio", 2.0}, {"znear", 0.1}};
    const double h = std::sqrt(0.5);
    g.j["nodes"][1] = {{"camera", 0}, {"translation", {0, 1, 5}}, {"rotation", {0, h, 0, h}}}; // 90 degrees about +y: -z turns to -x
    const Scene s = load(dir, g);
    CHECK(s.fov == Approx(90.0f));
    CHECK(s.width == 512);
    CHECK(s.height == 256);
    REQUIRE(s.camera.keys.size() == 1);
    const CameraKey &k = s.camera.keys[0];
    checkPoint(k.eye, 0, 1, 5);
    checkPoint(k.target, -1, 1, 5);
    checkPoint(k.up, 0, 1, 0);
    CHECK(!s.camera.animated());
}

TEST_CASE("glTF: an animated camera gets one key per frame, and --camera picks one by name", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["cameras"].push_back({{"name", "side"}, {"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.1}}}});
    g.node({{"name", "sideNode"}, {"camera", 1}, {"translation", {7, 0, 0}}});
    const int in = g.scalars({0, 1});
    const int out = g.vec3({0, 0, 5, 0, 0, 3});
    g.j["animations"] = animation(in, out, "LINEAR", 1, "translation");
    SceneOptions o;
    o.fps = 2;
    const Scene s = load(dir, g, o);
    REQUIRE(s.camera.keys.size() == 3);
    checkPoint(s.camera.keys[1].eye, 0, 0, 4);
    checkPoint(s.camera.keys[1].target, 0, 0, 3);
    CHECK(s.fov == Approx(90.0f)); // the first camera: yfov 90 degrees, aspect 1
    o.camera = "side";
    const Scene side = load(dir, g, o);
    checkPoint(side.camera.keys[0].eye, 7, 0, 0);
    CHECK(side.fov == Approx(2 * std::atan(std::tan(0.5)) * 180 / kPi));
    o.camera = "nowhere";
    CHECK_THROWS_WITH(load(dir, g, o), Catch::Contains("/cameras") && Catch::Contains("nowhere"));
}

TEST_CASE("glTF: a KHR_lights_punctual point light, its position through the hierarchy, range and directional lights warned of", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 8}, {"range", 5}},
                                                         {{"type", "directional"}, {"intensity", 3}}};
    const int lamp = g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {1, 2, 3}}}, false);
    const int sun = g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}}, false);
    g.j["nodes"][2] = {{"translation", {0, 1, 0}}, {"children", {lamp, sun}}};
    const Scene s = load(dir, g);
    REQUIRE(s.lights.size() == 1);
    checkPoint(s.lights[0].position, 1, 3, 3);
    CHECK(!s.lights[0].spot);
    CHECK(s.lights[0].intensity[0] == Approx(8.0f)); // candela as W/sr, one to one
    CHECK(s.lights[0].intensity[1] == Approx(4.0f));
    CHECK(s.lights[0].intensity[2] == Approx(2.0f));
    auto warned = [&](const std::string &part) { return std::count_if(s.warnings.begin(), s.warnings.end(), [&](const std::string &w) { return contains(w, part); }); };
    CHECK(warned("/extensions/KHR_lights_punctual/lights/1: directional light skipped") == 1);
    CHECK(warned("/extensions/KHR_lights_punctual/lights/0/range: ignored") == 1);
}

TEST_CASE("glTF: a spot light points down its node's -Z through a rotated hierarchy, with its cone angles and glTF's defaults", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    const double h = std::sqrt(0.5);
    g.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "spot"}, {"intensity", 3}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.6}}}},
                                                         {{"type", "spot"}, {"spot", nlohmann::json::object()}}};
    // The child turns -Z by 90 degrees about y to -X, the parent -X by 90 degrees about z to -Y.
    const int spot = g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {1, 2, 3}}, {"rotation", {0, h, 0, h}}}, false);
    const int plain = g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}}, false);
    g.j["nodes"][2] = {{"translation", {0, 1, 0}}, {"rotation", {0, 0, h, h}}, {"children", {spot, plain}}};
    const Scene s = load(dir, g);
    REQUIRE(s.lights.size() == 2);
    REQUIRE(s.lights[0].spot);
    checkPoint(s.lights[0].position, -2, 2, 3); // (0, 1, 0) + Rz(90) (1, 2, 3)
    checkPoint(s.lights[0].spot->direction, 0, -1, 0);
    CHECK(s.lights[0].spot->beamWidth == 0.2f); // innerConeAngle, radians
    CHECK(s.lights[0].spot->cutoffAngle == 0.6f); // outerConeAngle
    CHECK(s.lights[0].intensity[0] == Approx(3.0f));
    REQUIRE(s.lights[1].spot);
    checkPoint(s.lights[1].spot->direction, 0, 0, -1); // the parent's turn about z leaves -Z as it is
    CHECK(s.lights[1].spot->beamWidth == 0.0f);                  // glTF's default innerConeAngle
    CHECK(s.lights[1].spot->cutoffAngle == Approx(kPi / 4.0f));   // and outerConeAngle
}

TEST_CASE("glTF: an animated spot turns with its node", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "spot"}, {"spot", {{"outerConeAngle", 0.5}}}}};
    const double h = std::sqrt(0.5);
    const int in = g.scalars({0, 1});
    const int out = g.vec4({0, 0, 0, 1, 0, float(h), 0, float(h)}); // 0 -> 90 degrees about y
    g.j["animations"] = animation(in, out, "LINEAR", 2, "rotation");
    SceneOptions o;
    o.fps = 2;
    const Scene s = load(dir, g, o);
    REQUIRE(s.lights.size() == 1);
    REQUIRE(s.lights[0].spot);
    CHECK(s.lights[0].track.animated());
    const PointLight &l = s.lights[0];
    for (int f = 0; f < 3; ++f) {
        const double a = 0.25 * kPi * f; // 45 degrees a frame
        INFO("frame " << f);
        checkPoint(l.track.eval(float(f)).point(l.position), 0, 0, 2);
        checkPoint(l.track.eval(float(f)).vector(l.spot->direction), float(-std::sin(a)), 0, float(-std::cos(a)));
    }
}

TEST_CASE("glTF: skins and morph targets render the rest pose with one warning each", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 0}}};
    const std::vector<float> identity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    nlohmann::json skin = {{"joints", {1}}, {"inverseBindMatrices", g.accessor(identity, test::kFloat, "MAT4", 1)}}; // tinygltf asks for them
    g.j["skins"] = nlohmann::json::array({skin});
    g.j["nodes"][0]["skin"] = 0;
    const Scene s = load(dir, g);
    CHECK(std::count_if(s.warnings.begin(), s.warnings.end(), [](const std::string &w) { return contains(w, "morph targets"); }) == 1);
    CHECK(std::count_if(s.warnings.begin(), s.warnings.end(), [](const std::string &w) { return contains(w, "skinning"); }) == 1);
    CHECK(objectNamed(s, "quad").mesh.triangles.size() == 2);
}

TEST_CASE("glTF: a buffer in a .bin file beside the .gltf", "[gltf]") {
    test::TempDir dir;
    const GltfBuilder g = quadFile();
    test::writeFile(dir.file("quad.bin"), g.bin);
    const Scene s = loadScene(test::writeFile(dir.file("quad.gltf"), g.text("quad.bin")));
    CHECK(s.triangleCount() == 2);
    CHECK(s.name == "quad");
}

TEST_CASE("glTF: a buffer as a base64 data URI loads the same vertices as the same bytes in a .bin file", "[gltf]") {
    // The loader decodes data URIs itself and serves them to tinygltf as files (docs/performance.md, "glTF load time").
    test::TempDir dir;
    const GltfBuilder g = quadFile();
    test::writeFile(dir.file("quad.bin"), g.bin);
    const Scene fromBin = loadScene(test::writeFile(dir.file("quad.gltf"), g.text("quad.bin")));
    const Scene fromUri = loadScene(test::writeFile(dir.file("inline.gltf"), g.text()));
    REQUIRE(fromUri.objects.size() == fromBin.objects.size());
    for (size_t i = 0; i < fromBin.objects.size(); ++i) {
        const TriangleMesh &a = fromBin.objects[i].mesh, &b = fromUri.objects[i].mesh;
        REQUIRE(a.positions.size() == b.positions.size());
        for (size_t v = 0; v < a.positions.size(); ++v) CHECK((a.positions[v].array() == b.positions[v].array()).all());
        CHECK(a.triangles == b.triangles);
    }
    CHECK(fromUri.lights.size() == fromBin.lights.size());
    CHECK(fromUri.contentHash != 0);
}

TEST_CASE("glTF in a JSON scene: its meshes, materials and lights join the scene's, named after the object", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["materials"] = {{{"name", "red"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}, {"metallicFactor", 0}}}}};
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    test::writeFile(dir.file("part.gltf"), g.text());
    const std::string json = R"({"camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
        "materials": {"m": {"type": "diffuse"}},
        "objects": [{"name": "ball", "sphere": {"radius": 0.1}, "material": "m"},
                    {"name": "g", "gltf": "part.gltf"},
                    {"name": "h", "gltf": "part.gltf", "lights": false}]})";
    const Scene s = loadScene(test::writeFile(dir.file("s.json"), json));
    REQUIRE(s.objects.size() == 3);
    const Object &q = objectNamed(s, "g/quad");
    CHECK(s.materials[size_t(q.mesh.triangleMaterial[0])].name == "g/red");
    CHECK(s.lights.size() == 1); // g's; h leaves its light out
    CHECK(s.camera.keys[0].eye.z() == 3.0f);
    test::writeFile(dir.file("broken.gltf"), "{");
    const std::string bad = R"({"camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]}, "objects": [{"name": "g", "gltf": "broken.gltf"}]})";
    CHECK_THROWS_WITH(loadScene(test::writeFile(dir.file("bad.json"), bad)),
                      Catch::Contains("bad.json: objects[0].gltf: ") && Catch::Contains("broken.gltf"));
}

TEST_CASE("glTF: an unlit file warns that it renders black as a scene, not as an object of a lit JSON scene", "[gltf]") {
    test::TempDir dir;
    GltfBuilder g; // quadFile() without its light
    const int pos = g.vec3(test::unitQuad());
    const int idx = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, test::kU16, "SCALAR", 6);
    g.node({{"name", "quad"}, {"mesh", g.mesh(pos, idx)}});
    g.camera();
    test::writeFile(dir.file("unlit.gltf"), g.text());
    const Scene alone = loadScene(dir.file("unlit.gltf"));
    REQUIRE(alone.warnings.size() == 1);
    CHECK_THAT(alone.warnings[0], Catch::Contains("unlit.gltf") && Catch::Contains("renders black"));
    const std::string json = R"({"camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
        "materials": {"lamp": {"type": "emitter", "radiance": [1, 1, 1]}},
        "objects": [{"name": "g", "gltf": "unlit.gltf"},
                    {"name": "lamp", "sphere": {"center": [0, 0, 2], "radius": 0.1}, "material": "lamp"}]})";
    const Scene lit = loadScene(test::writeFile(dir.file("s.json"), json));
    CHECK(lit.warnings.empty());
}

namespace {

/// Two quads apart (one scaled and moved by its node), a point light, no camera; `light`: keep the light.
GltfBuilder cameralessFile(bool light) {
    GltfBuilder g;
    const int pos = g.vec3(test::unitQuad());
    const int idx = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, test::kU16, "SCALAR", 6);
    const int mesh = g.mesh(pos, idx);
    g.node({{"name", "a"}, {"mesh", mesh}, {"translation", {-3, 1, 0.5}}});
    g.node({{"name", "b"}, {"mesh", mesh}, {"translation", {2, -1, -2}}, {"scale", {2, 3, 1}}});
    if (light) {
        g.j["extensionsUsed"] = {"KHR_lights_punctual"};
        g.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 1.0}}};
        g.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {0, 0, 4}}});
    }
    return g;
}

} // namespace

TEST_CASE("glTF --default-camera: a file without a camera gets one looking down -Z that sees every corner of the bounds", "[gltf][default-camera]") {
    test::TempDir dir;
    SceneOptions options;
    options.defaultCamera = true;
    const Scene s = load(dir, cameralessFile(true), options);
    REQUIRE(s.camera.keys.size() == 1);
    const CameraKey &key = s.camera.keys[0];
    CHECK((key.target - key.eye).normalized().isApprox(Vector3f(0, 0, -1), 1e-6f));
    // The vertices by hand: quad a spans x -3..-2, y 1..2, z 0.5; quad b x 2..4, y -1..2, z -2.
    const Vector3f lo(-3, -1, -2), hi(4, 2, 0.5);
    const Camera cam = Camera::lookAt(key, s.fov, s.width, s.height);
    for (int c = 0; c < 8; ++c) {
        const Point3f p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
        float px = -1, py = -1;
        REQUIRE(cam.project(p, px, py));
        INFO("corner " << p.transpose() << " at pixel " << px << ", " << py);
        CHECK(px >= 0.0f);
        CHECK(px <= float(s.width));
        CHECK(py >= 0.0f);
        CHECK(py <= float(s.height));
    }
    // The target is the bounds' centre, and the bounding sphere (half the diagonal) just fits: its edge is near the image's.
    CHECK(key.target.isApprox(0.5f * (lo + hi), 1e-5f));
    const float r = 0.5f * (hi - lo).norm(), d = (key.eye - key.target).norm();
    CHECK(r / std::sqrt(d * d - r * r) == Approx(std::tan(0.5 * s.fov * M_PI / 180.0)).epsilon(1e-4));
    REQUIRE(s.notes.size() == 1);
    CHECK(contains(s.notes[0], "s.gltf: no perspective camera: added one at"));
    CHECK(s.lights.size() == 1); // the file's own light, nothing added

    // A file with a camera keeps it, with the flag or without.
    GltfBuilder withCamera = cameralessFile(true);
    withCamera.camera({0, 0, 9});
    const Scene kept = load(dir, withCamera, options, "cam.gltf");
    REQUIRE(kept.camera.keys.size() == 1);
    CHECK(kept.camera.keys[0].eye.isApprox(Vector3f(0, 0, 9)));
    CHECK(kept.notes.empty());
}

TEST_CASE("glTF --default-light: a file without lights and emitters gets a point light that lights what the camera sees", "[gltf][default-light]") {
    test::TempDir dir;
    GltfBuilder g = cameralessFile(false);
    g.camera({0, 0, 12});
    const RenderSettings rs = test::smallSettings(16, 16, 4, 1);
    auto imageLuminance = [&](const Scene &s) {
        const Image img = test::renderPt(s, rs, 1);
        double sum = 0.0;
        for (const Color3f &p : img.pixels) sum += luminance(p);
        return sum;
    };
    const Scene dark = load(dir, g, {}, "dark.gltf");
    CHECK(dark.lights.empty());
    CHECK(imageLuminance(dark) == 0.0);
    SceneOptions options;
    options.defaultLight = true;
    const Scene lit = load(dir, g, options, "lit.gltf");
    REQUIRE(lit.lights.size() == 1);
    CHECK(lit.warnings.empty()); // no "renders black"
    REQUIRE(lit.notes.size() == 1);
    CHECK(contains(lit.notes[0], "lit.gltf: no light and no emitter: added a white point light"));
    CHECK(lit.lights[0].position.z() > 0.5f); // in front of both quads, which face +z
    CHECK(imageLuminance(lit) > 0.0);
    // A file with a light keeps it alone.
    GltfBuilder withLight = cameralessFile(true);
    withLight.camera({0, 0, 12});
    const Scene kept = load(dir, withLight, options, "kept.gltf");
    REQUIRE(kept.lights.size() == 1);
    CHECK(kept.lights[0].position.isApprox(Vector3f(0, 0, 4)));
    CHECK(kept.notes.empty());
}

TEST_CASE("glTF: the shipped scene loads with a camera, an emitter, a light and motion", "[gltf]") {
    const Scene s = loadScene(test::sourcePath("scenes/gltf/glossy-slide.gltf"));
    CHECK(s.warnings.empty());
    CHECK(s.frames > 1);
    CHECK(s.lights.size() == 1);
    CHECK(s.lights[0].track.animated());
    bool moving = false, emitter = false, glossy = false;
    for (const Object &o : s.objects) moving = moving || o.track.animated();
    for (const Material &m : s.materials) {
        emitter = emitter || m.isEmitter();
        glossy = glossy || (m.bsdf && m.bsdf->isGlossy());
    }
    CHECK(moving);
    CHECK(emitter);
    CHECK(glossy);
}

// ---- Bad input: one line naming the file and the JSON path.

TEST_CASE("glTF bad input: malformed JSON names the line", "[gltf][bad-input]") {
    test::TempDir dir;
    const std::string msg = errorFor(dir, "{\n \"asset\": {\"version\": \"2.0\"},\n \"nodes\": [}\n");
    CHECK(contains(msg, "invalid JSON"));
    CHECK(contains(msg, "line 3"));
}

TEST_CASE("glTF bad input: a missing buffer file", "[gltf][bad-input]") {
    test::TempDir dir;
    const std::string msg = errorFor(dir, quadFile().text("missing.bin"));
    CHECK(contains(msg, "/buffers/0/uri"));
    CHECK(contains(msg, "missing.bin"));
}

TEST_CASE("glTF bad input: a .bin file shorter than the buffer's byteLength", "[gltf][bad-input]") {
    test::TempDir dir;
    const GltfBuilder g = quadFile();
    test::writeFile(dir.file("short.bin"), g.bin.substr(0, 10));
    CHECK(contains(errorFor(dir, g.text("short.bin")), "/buffers/0/byteLength"));
}

TEST_CASE("glTF bad input: a bufferView past the end of its buffer", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["bufferViews"][1]["byteLength"] = 400;
    CHECK(contains(errorFor(dir, g.text()), "/bufferViews/1/byteLength"));
}

TEST_CASE("glTF bad input: an accessor that needs more bytes than its bufferView has", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["accessors"][0]["count"] = 5;
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/accessors/0/count"));
    CHECK(contains(msg, "need 60 bytes"));
}

TEST_CASE("glTF bad input: an accessor index out of range", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/meshes/0/primitives/0/attributes/POSITION"));
    CHECK(contains(msg, "out of range"));
}

TEST_CASE("glTF bad input: an accessor without a bufferView", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["accessors"][0].erase("bufferView"); // zeros by the spec: trc refuses them (no sparse accessors either)
    CHECK(contains(errorFor(dir, g.text()), "/accessors/0/bufferView"));
}

TEST_CASE("glTF bad input: an index beyond the vertex count", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g;
    const int pos = g.vec3(test::unitQuad());
    const int idx = g.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 9}, test::kU16, "SCALAR", 6);
    g.node({{"mesh", g.mesh(pos, idx)}});
    g.camera();
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/accessors/1"));
    CHECK(contains(msg, "index 9"));
    CHECK(contains(msg, "vertex count 4"));
}

TEST_CASE("glTF bad input: a required extension trc does not read", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["extensionsRequired"] = {"KHR_lights_punctual", "KHR_draco_mesh_compression"};
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/extensionsRequired/1"));
    CHECK(contains(msg, "KHR_draco_mesh_compression"));
}

TEST_CASE("glTF bad input: NaN in a vertex, an overflowing number in a transform", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 1, std::nanf(""), 0});
    g.node({{"mesh", g.mesh(pos)}});
    g.camera();
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/accessors/0"));
    CHECK(contains(msg, "not finite"));
    // JSON has no NaN or infinity; a number beyond a double's range is rejected where it stands.
    std::string text = quadFile().text();
    text.replace(text.find("\"translation\""), 13, "\"scale\": [1e999, 1, 1], \"translation\"");
    const std::string inf = errorFor(dir, text);
    CHECK(contains(inf, "invalid JSON"));
    CHECK(contains(inf, "number overflow parsing '1e999'"));
}

TEST_CASE("glTF bad input: NaN in an animation's output names its accessor", "[gltf][bad-input]") {
    test::TempDir dir;
    const GltfBuilder g = animatedFile("LINEAR", {0, 1}, {0, 0, 0, std::nanf(""), 0, 0});
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/accessors/"));
    CHECK(contains(msg, "/animations/0/samplers/0/output"));
}

TEST_CASE("glTF bad input: a primitive mode other than TRIANGLES", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["meshes"][0]["primitives"][0]["mode"] = 1; // LINES
    CHECK(contains(errorFor(dir, g.text()), "/meshes/0/primitives/0/mode"));
}

TEST_CASE("glTF bad input: an animated non-uniform scale names the channel", "[gltf][bad-input]") {
    test::TempDir dir;
    const GltfBuilder g = animatedFile("LINEAR", {0, 1}, {1, 1, 1, 1, 2, 1}, "scale");
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/animations/0/channels/0"));
    CHECK(contains(msg, "not uniform"));
}

TEST_CASE("glTF bad input: an animated node below a static non-uniform scale", "[gltf][bad-input]") {
    test::TempDir dir;
    const float h = std::sqrt(0.5f);
    GltfBuilder g = animatedFile("LINEAR", {0, 1}, {0, 0, 0, 1, h, 0, 0, h}, "rotation"); // a quarter turn about x
    const int box = 0;
    const int top = g.node({{"scale", {1, 4, 1}}, {"children", {box}}}, false);
    g.j["scenes"][0]["nodes"] = {top, 1, 2};
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/nodes/0"));
    CHECK(contains(msg, "not a translation, rotation and uniform scale"));
}

TEST_CASE("glTF bad input: a spot's cone angles outside 0 <= inner < outer <= pi/2 name the JSON path", "[gltf][bad-input]") {
    test::TempDir dir;
    auto withCone = [&](double inner, double outer) {
        GltfBuilder g = quadFile();
        g.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "spot"}, {"spot", {{"innerConeAngle", inner}, {"outerConeAngle", outer}}}}};
        return g.text();
    };
    const std::string at = "/extensions/KHR_lights_punctual/lights/0/spot/";
    CHECK(contains(errorFor(dir, withCone(0.1, 1.6)), at + "outerConeAngle: must be in (0, pi/2] radians"));
    CHECK(contains(errorFor(dir, withCone(0.0, 0.0)), at + "outerConeAngle: must be in (0, pi/2] radians"));
    CHECK(contains(errorFor(dir, withCone(0.0, -0.5)), at + "outerConeAngle"));
    CHECK(contains(errorFor(dir, withCone(0.8, 0.5)), at + "innerConeAngle: must be in [0, outerConeAngle)"));
    CHECK(contains(errorFor(dir, withCone(0.5, 0.5)), at + "innerConeAngle"));
    CHECK(contains(errorFor(dir, withCone(-0.1, 0.5)), at + "innerConeAngle"));
    CHECK_NOTHROW(loadScene(test::writeFile(dir.file("edge.gltf"), withCone(0.0, 1.5707963267948966)))); // pi/2 itself is allowed
}

TEST_CASE("glTF bad input: no camera", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j.erase("cameras");
    g.j["nodes"][1].erase("camera");
    const std::string msg = errorFor(dir, g.text());
    CHECK(contains(msg, "/cameras"));
    CHECK(contains(msg, "no perspective camera"));
    CHECK(contains(msg, "--default-camera"));
}

TEST_CASE("glTF bad input: a node reached twice", "[gltf][bad-input]") {
    test::TempDir dir;
    GltfBuilder g = quadFile();
    g.j["nodes"][1]["children"] = {1};
    CHECK(contains(errorFor(dir, g.text()), "/nodes/1/children/0"));
}

TEST_CASE("glTF bad input: a truncated or foreign .glb", "[gltf][bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, "glTF\x02", "bad.glb"), "not a GLB file"));
    CHECK(contains(errorFor(dir, quadFile().text(), "bad.glb"), "not a GLB file"));
}

TEST_CASE("glTF: a .glb with its BIN chunk loads as the same scene as the .gltf", "[gltf]") {
    test::TempDir dir;
    const GltfBuilder g = quadFile();
    nlohmann::json j = g.j;
    j["buffers"] = {{{"byteLength", g.bin.size()}}};
    std::string json = j.dump();
    while (json.size() % 4) json += ' ';
    std::string bin = g.bin;
    while (bin.size() % 4) bin.push_back('\0');
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char *>(&v), 4); };
    const std::string glb = "glTF" + u32(2) + u32(uint32_t(12 + 8 + json.size() + 8 + bin.size())) + u32(uint32_t(json.size())) + "JSON" + json +
                            u32(uint32_t(bin.size())) + std::string("BIN\0", 4) + bin;
    const Scene s = loadScene(test::writeFile(dir.file("quad.glb"), glb));
    REQUIRE(s.objects.size() == 1);
    checkPoint(s.objects[0].mesh.positions[2], 1, 1, 0);
    CHECK(s.lights.size() == 1);
}
