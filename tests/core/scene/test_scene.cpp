#include "core/scene/scene.h"
#include "brdf/material_table.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace trc;

TEST_CASE("every shipped scene parses", "[scene]") {
    size_t count = 0;
    for (const auto &e : std::filesystem::directory_iterator(test::sourcePath("scenes"))) {
        if (e.path().extension() != ".json") continue;
        INFO(e.path().string());
        const Scene s = loadScene(e.path().string());
        CHECK(s.frames >= 1);
        CHECK(!s.objects.empty());
        CHECK(s.warnings.empty());
        ++count;
    }
    CHECK(count >= 5);
}

TEST_CASE("the demo scene is the Cornell box with a GGX tall block", "[scene]") {
    const Scene s = loadScene(test::sourcePath("scenes/cornell-box.json"));
    CHECK(s.name == "cornell-box");
    CHECK(s.frames == 1);
    bool ggx = false, emitter = false;
    for (const Material &m : s.materials) {
        ggx = ggx || m.type == "ggx";
        emitter = emitter || m.isEmitter();
    }
    CHECK(ggx);
    CHECK(emitter);
}

TEST_CASE("shared meshes keep their triangle counts", "[scene]") {
    const Scene s = loadScene(test::sourcePath("scenes/flythrough.json"));
    size_t spot = 0, teapot = 0;
    for (const Object &o : s.objects) {
        if (o.name.find("spot") != std::string::npos || o.name.find("cow") != std::string::npos) spot = o.mesh.triangles.size();
        if (o.name.find("teapot") != std::string::npos) teapot = o.mesh.triangles.size();
        if (!o.isSphere && o.mesh.triangles.size() > 1000) CHECK(o.mesh.normals.size() == o.mesh.positions.size()); // "smooth": true
    }
    CHECK(spot == 5856);
    CHECK(teapot == 6320);
}

TEST_CASE("quads are two triangles facing edge_u x edge_v", "[scene]") {
    const Scene s = parseScene(R"({"camera": {"keys": [{"eye": [0, 0, 1], "target": [0, 0, 0]}]},
        "materials": {"e": {"type": "emitter", "radiance": [1, 1, 1]}},
        "objects": [{"name": "q", "quad": {"origin": [0, 2, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1]}, "material": "e"}]})",
                               "quad.json");
    const TriangleMesh &m = s.objects[0].mesh;
    REQUIRE(m.triangles.size() == 2);
    for (size_t t = 0; t < 2; ++t) {
        const auto &tri = m.triangles[t];
        const Vector3f n = (m.positions[tri[1]] - m.positions[tri[0]]).cross(m.positions[tri[2]] - m.positions[tri[0]]).normalized();
        CHECK((n - Vector3f(0, -1, 0)).norm() < 1e-6f); // x cross z = -y
        CHECK(m.area(t) == Approx(0.5f));
    }
}

TEST_CASE("MTL materials map Kd to diffuse, Ks/Ns to phong and Ke to emitter", "[scene]") {
    test::TempDir dir;
    test::writeFile(dir.file("m.mtl"), "newmtl matte\nKd 0.5 0.4 0.3\nnewmtl shiny\nKd 0.1 0.1 0.1\nKs 0.6 0.6 0.6\nNs 40\nnewmtl lamp\nKe 5 5 5\n");
    test::writeFile(dir.file("m.obj"),
                    "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nusemtl matte\nf 1 2 3\nusemtl shiny\nf 1 2 4\nusemtl lamp\nf 1 3 4\n");
    const Scene s = loadScene(test::writeFile(dir.file("s.json"), R"({"camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
        "objects": [{"name": "thing", "mesh": "m.obj"}]})"));
    const Object &o = s.objects[0];
    REQUIRE(o.mesh.triangles.size() == 3);
    CHECK(s.materials[size_t(o.materialOf(0))].type == "diffuse");
    CHECK(s.materials[size_t(o.materialOf(0))].name == "thing/matte");
    CHECK(s.materials[size_t(o.materialOf(1))].type == "phong");
    CHECK(s.materials[size_t(o.materialOf(2))].type == "emitter");
    CHECK(s.materials[size_t(o.materialOf(2))].radiance.x() == 5.0f);
}

TEST_CASE("smooth normals average the faces around a vertex", "[scene]") {
    test::TempDir dir;
    // Two faces of a roof meeting at 90 degrees along the x axis.
    test::writeFile(dir.file("roof.obj"), "v 0 0 0\nv 1 0 0\nv 0 -1 1\nv 1 -1 1\nv 0 -1 -1\nv 1 -1 -1\nf 1 3 4 2\nf 1 2 6 5\n");
    const Scene s = loadScene(test::writeFile(dir.file("s.json"), R"({"camera": {"keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
        "materials": {"m": {"type": "diffuse"}}, "objects": [{"name": "roof", "mesh": "roof.obj", "material": "m", "smooth": true}]})"));
    const TriangleMesh &m = s.objects[0].mesh;
    REQUIRE(m.normals.size() == m.positions.size());
    // Vertex 0 is on the ridge: its normal points straight up.
    CHECK((m.normals[0] - Vector3f(0, 1, 0)).norm() < 1e-5f);
}

TEST_CASE("a spot light's axis from direction or target, its angles in degrees, Mitsuba's defaults, and point lights without a cone", "[scene]") {
    const Scene s = parseScene(R"({"camera": {"keys": [{"eye": [0, 0, 1], "target": [0, 0, 0]}]}, "objects": [],
        "lights": [{"type": "spot", "position": [1, 2, 3], "intensity": [1, 1, 1], "direction": [0, -2, 0], "beam_width": 10, "cutoff_angle": 40},
                   {"type": "spot", "position": [1, 2, 3], "intensity": [1, 1, 1], "target": [4, 2, -1]},
                   {"type": "spot", "position": [0, 0, 0], "intensity": [1, 1, 1], "direction": [1, 0, 0], "cutoff_angle": 60},
                   {"type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1]}]})",
                               "spots.json");
    REQUIRE(s.lights.size() == 4);
    REQUIRE(s.lights[0].spot);
    CHECK((s.lights[0].spot->direction - Vector3f(0, -1, 0)).norm() < 1e-7f);
    CHECK(s.lights[0].spot->beamWidth == degToRad(10.0f));
    CHECK(s.lights[0].spot->cutoffAngle == degToRad(40.0f));
    REQUIRE(s.lights[1].spot);
    CHECK((s.lights[1].spot->direction - Vector3f(0.6f, 0, -0.8f)).norm() < 1e-6f); // (3, 0, -4) / 5
    CHECK(s.lights[1].spot->cutoffAngle == degToRad(20.0f));                       // Mitsuba's default
    CHECK(s.lights[1].spot->beamWidth == degToRad(15.0f));                         // 3/4 of the cutoff
    CHECK(s.lights[2].spot->beamWidth == degToRad(45.0f));
    CHECK(!s.lights[3].spot);
}
