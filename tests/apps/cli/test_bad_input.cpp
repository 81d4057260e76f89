// Every kind of bad scene input is rejected with one line naming the file
// (and the OBJ file) and the key or line at fault.
#include "core/util/error.h"
#include "brdf/material_table.h"
#include "core/scene/scene.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

namespace {

const char *kCamera = R"("camera": {"resolution": [8, 8], "fov": 40, "keys": [{"frame": 0, "eye": [0, 1, 3], "target": [0, 1, 0], "up": [0, 1, 0]}]})";

/// A valid scene with `material` and `object` spliced in.
std::string sceneWith(const std::string &material, const std::string &object, const std::string &extra = "") {
    return std::string("{") + kCamera + R"(, "materials": {"m": {"type": "diffuse"})" + (material.empty() ? "" : ", " + material) +
           R"(}, "objects": [{"name": "a", "sphere": {"radius": 1}, "material": "m"})" + (object.empty() ? "" : ", " + object) + "]" +
           extra + "}";
}

/// The error message for scene text written to a file in dir.
std::string errorFor(const test::TempDir &dir, const std::string &text) {
    const std::string path = test::writeFile(dir.file("bad.json"), text);
    try {
        loadScene(path);
    } catch (const InputError &e) {
        const std::string msg = e.what();
        CHECK(msg.find('\n') == std::string::npos);  // one line
        CHECK(msg.find(path) != std::string::npos);  // names the scene file
        return msg;
    }
    FAIL("scene was accepted: " << text);
    return "";
}

bool contains(const std::string &s, const std::string &part) { return s.find(part) != std::string::npos; }

} // namespace

TEST_CASE("the valid base scene loads", "[bad-input]") {
    test::TempDir dir;
    CHECK_NOTHROW(loadScene(test::writeFile(dir.file("ok.json"), sceneWith("", ""))));
}

TEST_CASE("invalid JSON names the line", "[bad-input]") {
    test::TempDir dir;
    const std::string msg = errorFor(dir, "{\n  \"frames\": 3,\n  \"camera\": [}\n");
    CHECK(contains(msg, "invalid JSON"));
    CHECK(contains(msg, "line 3"));
}

TEST_CASE("a number too large for a double is invalid JSON (found by fuzz_scene)", "[bad-input]") {
    test::TempDir dir;
    const std::string msg = errorFor(dir, R"({"frames": 2E2222})");
    CHECK(contains(msg, "invalid JSON"));
    CHECK(contains(msg, "number overflow"));
}

TEST_CASE("truncated JSON", "[bad-input]") {
    test::TempDir dir;
    const std::string full = sceneWith("", "");
    CHECK(contains(errorFor(dir, full.substr(0, full.size() / 2)), "invalid JSON"));
}

TEST_CASE("a missing scene file", "[bad-input]") {
    CHECK_THROWS_WITH(loadScene("/nonexistent/scene.json"), Catch::Contains("/nonexistent/scene.json") && Catch::Contains("cannot open"));
}

TEST_CASE("a missing required key", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, R"({"objects": []})"), "missing required key 'camera'"));
    CHECK(contains(errorFor(dir, std::string("{") + kCamera + "}"), "missing required key 'objects'"));
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "sphere": {}, "material": "m"})")), "objects[1].sphere: missing required key 'radius'"));
}

TEST_CASE("a value of the wrong type", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, sceneWith("", "", R"(, "frames": "ten")")), "frames: expected an integer"));
    CHECK(contains(errorFor(dir, sceneWith(R"("x": {"type": "diffuse", "albedo": "red"})", "")), "materials.x.albedo: expected an array of 3 numbers"));
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "sphere": {"radius": [1]}, "material": "m"})")), "objects[1].sphere.radius: expected a number"));
}

TEST_CASE("an unknown key is a typo, not a silent default", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, sceneWith(R"("x": {"type": "phong", "exponnet": 3})", "")), "materials.x.exponnet: unknown key"));
}

TEST_CASE("an unknown material type", "[bad-input]") {
    test::TempDir dir;
    const std::string msg = errorFor(dir, sceneWith(R"("x": {"type": "velvet"})", ""));
    CHECK(contains(msg, "materials.x.type: unknown material type 'velvet'"));
}

TEST_CASE("an undefined material name", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "sphere": {"radius": 1}, "material": "nope"})")), "objects[1].material: undefined material 'nope'"));
}

TEST_CASE("a missing OBJ file", "[bad-input]") {
    test::TempDir dir;
    const std::string msg = errorFor(dir, sceneWith("", R"({"name": "b", "mesh": "missing.obj", "material": "m"})"));
    CHECK(contains(msg, "objects[1].mesh"));
    CHECK(contains(msg, "missing.obj: cannot open OBJ file"));
}

TEST_CASE("an unreadable OBJ file", "[bad-input]") {
    test::TempDir dir;
    std::filesystem::create_directory(dir.file("folder.obj"));
    const std::string msg = errorFor(dir, sceneWith("", R"({"name": "b", "mesh": "folder.obj", "material": "m"})"));
    CHECK(contains(msg, "objects[1].mesh"));
    CHECK(contains(msg, "folder.obj"));
}

TEST_CASE("an OBJ face index out of range names the OBJ line", "[bad-input]") {
    test::TempDir dir;
    test::writeFile(dir.file("tri.obj"), "# a triangle\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
    const std::string msg = errorFor(dir, sceneWith("", R"({"name": "b", "mesh": "tri.obj", "material": "m"})"));
    CHECK(contains(msg, "tri.obj: line 6: face index 9 out of range (3 vertices)"));
}

TEST_CASE("an OBJ with no triangles", "[bad-input]") {
    test::TempDir dir;
    test::writeFile(dir.file("empty.obj"), "v 0 0 0\nv 1 0 0\n");
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "mesh": "empty.obj", "material": "m"})")), "empty.obj: OBJ has no triangles"));
    test::writeFile(dir.file("flat.obj"), "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "mesh": "flat.obj", "material": "m"})")), "flat.obj: OBJ has no triangles (all 1 are degenerate)"));
}

TEST_CASE("degenerate triangles are skipped and counted in a warning", "[bad-input]") {
    test::TempDir dir;
    test::writeFile(dir.file("mixed.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 2\n");
    const Scene s = loadScene(test::writeFile(dir.file("ok.json"), sceneWith("", R"({"name": "b", "mesh": "mixed.obj", "material": "m"})")));
    CHECK(s.objects[1].mesh.triangles.size() == 1);
    CHECK(s.skippedDegenerateTriangles == 2);
    REQUIRE(s.warnings.size() == 1);
    CHECK(contains(s.warnings[0], "skipped 2 degenerate triangles"));
}

TEST_CASE("a negative or zero radius, scale, alpha or exponent", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "sphere": {"radius": 0}, "material": "m"})")), "objects[1].sphere.radius: must be > 0"));
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "sphere": {"radius": -2}, "material": "m"})")), "objects[1].sphere.radius: must be > 0"));
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "sphere": {"radius": 1}, "material": "m", "keys": [{"frame": 0, "scale": 0}]})")),
                   "objects[1].keys[0].scale: must be > 0"));
    CHECK(contains(errorFor(dir, sceneWith(R"("g": {"type": "ggx", "alpha": 0})", "")), "materials.g.alpha: must be > 0"));
    CHECK(contains(errorFor(dir, sceneWith(R"("p": {"type": "phong", "exponent": -3})", "")), "materials.p.exponent: must be > 0"));
}

TEST_CASE("a negative radiance or albedo component", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, sceneWith(R"("e": {"type": "emitter", "radiance": [1, -1, 1]})", "")), "materials.e.radiance[1]: must be >= 0"));
    CHECK(contains(errorFor(dir, sceneWith(R"("d": {"type": "diffuse", "albedo": [0.5, 0.5, -0.1]})", "")), "materials.d.albedo[2]: must be >= 0"));
}

TEST_CASE("a zero-area quad", "[bad-input]") {
    test::TempDir dir;
    const std::string msg = errorFor(dir, sceneWith("", R"({"name": "q", "quad": {"origin": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [2, 0, 0]}, "material": "m"})"));
    CHECK(contains(msg, "objects[1].quad: quad has zero area"));
}

TEST_CASE("a resolution below 1", "[bad-input]") {
    test::TempDir dir;
    const std::string text = R"({"camera": {"resolution": [0, 8], "keys": [{"eye": [0, 0, 1], "target": [0, 0, 0]}]}, "objects": []})";
    CHECK(contains(errorFor(dir, text), "camera.resolution: resolution must be at least 1x1"));
}

TEST_CASE("a fov outside (0, 180)", "[bad-input]") {
    test::TempDir dir;
    for (const char *fov : {"0", "180", "-5", "270"}) {
        const std::string text = std::string(R"({"camera": {"fov": )") + fov + R"(, "keys": [{"eye": [0, 0, 1], "target": [0, 0, 0]}]}, "objects": []})";
        CHECK(contains(errorFor(dir, text), "camera.fov: fov must be in (0, 180)"));
    }
}

TEST_CASE("frames below 1", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, sceneWith("", "", R"(, "frames": 0)")), "frames: frames must be >= 1"));
}

TEST_CASE("an empty camera keys list", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, R"({"camera": {"keys": []}, "objects": []})"), "camera.keys: camera needs at least one key"));
}

TEST_CASE("duplicate key frames", "[bad-input]") {
    test::TempDir dir;
    const std::string obj = R"({"name": "b", "sphere": {"radius": 1}, "material": "m", "keys": [{"frame": 2}, {"frame": 1}, {"frame": 2, "scale": 2}]})";
    CHECK(contains(errorFor(dir, sceneWith("", obj)), "objects[1].keys[2].frame: duplicate key frame"));
}

TEST_CASE("a degenerate camera", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, R"({"camera": {"keys": [{"eye": [0, 0, 0], "target": [0, 0, 0]}]}, "objects": []})"), "eye and target coincide"));
    CHECK(contains(errorFor(dir, R"({"camera": {"keys": [{"eye": [0, 0, 0], "target": [0, 1, 0], "up": [0, 2, 0]}]}, "objects": []})"), "up is zero or parallel"));
}

TEST_CASE("an object needs exactly one shape and unique names", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "b", "material": "m"})")), "exactly one of 'mesh', 'sphere' or 'quad'"));
    CHECK(contains(errorFor(dir, sceneWith("", R"({"name": "a", "sphere": {"radius": 1}, "material": "m"})")), "duplicate object name 'a'"));
}

TEST_CASE("an unknown light type", "[bad-input]") {
    test::TempDir dir;
    CHECK(contains(errorFor(dir, sceneWith("", "", R"(, "lights": [{"type": "area", "position": [0, 0, 0], "intensity": [1, 1, 1]}])")),
                   "lights[0].type: unknown light type 'area' (known: point, spot)"));
}

TEST_CASE("a bad spot light names the key: its axis, its angles, and spot keys on a point light", "[bad-input]") {
    test::TempDir dir;
    auto spot = [&](const std::string &keys) {
        return errorFor(dir, sceneWith("", "", R"(, "lights": [{"type": "spot", "position": [0, 1, 0], "intensity": [1, 1, 1])" +
                                                   (keys.empty() ? "" : ", " + keys) + "}]"));
    };
    const std::string axis = R"("direction": [0, -1, 0], )";
    CHECK(contains(spot(""), "lights[0]: a spot light needs \"direction\" or \"target\""));
    CHECK(contains(spot(R"("direction": [0, -1, 0], "target": [0, 0, 0])"), "lights[0]: give \"direction\" or \"target\", not both"));
    CHECK(contains(spot(R"("direction": [0, 0, 0])"), "lights[0].direction: must be a non-zero vector"));
    CHECK(contains(spot(R"("target": [0, 1, 0])"), "lights[0].target: must differ from position"));
    CHECK(contains(spot(R"("direction": [0, -1])"), "lights[0].direction: expected an array of 3 numbers"));
    CHECK(contains(spot(axis + R"("cutoff_angle": 0)"), "lights[0].cutoff_angle: must be in (0, 180] degrees (got 0)"));
    CHECK(contains(spot(axis + R"("cutoff_angle": -5)"), "lights[0].cutoff_angle: must be in (0, 180] degrees (got -5)"));
    CHECK(contains(spot(axis + R"("cutoff_angle": 181)"), "lights[0].cutoff_angle: must be in (0, 180] degrees (got 181)"));
    CHECK(contains(spot(axis + R"("cutoff_angle": "wide")"), "lights[0].cutoff_angle: expected a number"));
    CHECK(contains(spot(axis + R"("cutoff_angle": 30, "beam_width": 31)"), "lights[0].beam_width: must be in [0, cutoff_angle] = [0, 30] degrees (got 31)"));
    CHECK(contains(spot(axis + R"("beam_width": -1)"), "lights[0].beam_width: must be in [0, cutoff_angle] = [0, 20] degrees (got -1)"));
    CHECK(contains(spot(axis + R"("beam_width": 25)"), "lights[0].beam_width: must be in [0, cutoff_angle] = [0, 20] degrees (got 25)")); // the default cutoff
    CHECK(contains(spot(axis + R"("cone": 30)"), "lights[0].cone: unknown key"));
    CHECK(contains(errorFor(dir, sceneWith("", "", R"(, "lights": [{"type": "point", "position": [0, 1, 0], "intensity": [1, 1, 1], "direction": [0, -1, 0]}])")),
                   "lights[0].direction: unknown key"));
    // A NaN cannot be written in JSON; a number beyond a float is out of range.
    CHECK(contains(spot(axis + R"("cutoff_angle": 1e39)"), "lights[0].cutoff_angle: number out of range"));
}
