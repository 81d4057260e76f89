#include "core/render/accel.h"
#include "brdf/material_table.h"
#include "core/util/rng.h"
#include "core/util/sampling.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

#include <vector>

using namespace trc;

static const char *kScene = R"({
  "frames": 20,
  "camera": {"keys": [{"eye": [0, 0, 10], "target": [0, 0, 0]}]},
  "materials": {"m": {"type": "diffuse"}},
  "objects": [
    {"name": "wall", "quad": {"origin": [-1, -1, -2], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0]}, "material": "m",
     "keys": [{"frame": 0}, {"frame": 10, "translate": [0, 0, -1]}]},
    {"name": "ball", "sphere": {"center": [5, 0, -5], "radius": 1}, "material": "m",
     "keys": [{"frame": 0}, {"frame": 10, "translate": [3, 0, 0], "scale": 2}]}
  ]
})";

TEST_CASE("hit distances on a quad and a sphere", "[accel]") {
    const Scene scene = parseScene(kScene, "accel.json");
    Accel accel(scene);
    Hit hit;
    REQUIRE(accel.intersect(Ray(Point3f(0, 0, 0), Vector3f(0, 0, -1)), hit));
    CHECK(hit.t == Approx(2.0f));
    CHECK(hit.object == 0);
    CHECK(std::abs(hit.ng.z()) == Approx(1.0f));

    REQUIRE(accel.intersect(Ray(Point3f(5, 0, 0), Vector3f(0, 0, -1)), hit));
    CHECK(hit.t == Approx(4.0f));
    CHECK(hit.object == 1);
    CHECK((hit.ng - Vector3f(0, 0, 1)).norm() < 1e-5f);
    CHECK((hit.p - Point3f(5, 0, -4)).norm() < 1e-5f);

    CHECK_FALSE(accel.intersect(Ray(Point3f(0, 0, 0), Vector3f(0, 0, 1)), hit));
}

TEST_CASE("instances follow their keys", "[accel]") {
    const Scene scene = parseScene(kScene, "accel.json");
    Accel accel(scene);
    accel.setFrame(10.0f);
    Hit hit;
    REQUIRE(accel.intersect(Ray(Point3f(0, 0, 0), Vector3f(0, 0, -1)), hit));
    CHECK(hit.t == Approx(3.0f));
    // Sphere centre (5,0,-5) scaled by 2 then moved by (3,0,0): centre (13,0,-10), radius 2.
    REQUIRE(accel.intersect(Ray(Point3f(13, 0, 0), Vector3f(0, 0, -1)), hit));
    CHECK(hit.t == Approx(8.0f));
    accel.setFrame(5.0f); // halfway: wall at z = -2.5
    REQUIRE(accel.intersect(Ray(Point3f(0, 0, 0), Vector3f(0, 0, -1)), hit));
    CHECK(hit.t == Approx(2.5f));
}

TEST_CASE("occlusion respects tmax", "[accel]") {
    const Scene scene = parseScene(kScene, "accel.json");
    Accel accel(scene);
    CHECK_FALSE(accel.occluded(Ray(Point3f(0, 0, 0), Vector3f(0, 0, -1), 1.99f)));
    CHECK(accel.occluded(Ray(Point3f(0, 0, 0), Vector3f(0, 0, -1), 2.01f)));
}

TEST_CASE("self-intersection offsets work at every scene scale", "[accel]") {
    for (float s : {1e-3f, 1.0f, 1e4f}) {
        const std::string json = R"({"camera": {"keys": [{"eye": [0, 0, 1], "target": [0, 0, 0]}]},
          "materials": {"m": {"type": "diffuse"}},
          "objects": [{"name": "ball", "sphere": {"center": [0, 0, -5], "radius": 1}, "material": "m", "keys": [{"frame": 0, "scale": )" +
                                 std::to_string(s) + R"(}]},
                      {"name": "tri", "quad": {"origin": [3, -1, -1], "edge_u": [0, 2, 0], "edge_v": [0, 0, 2]}, "material": "m", "keys": [{"frame": 0, "scale": )" +
                                 std::to_string(s) + R"(}]}]})";
        INFO("scale " << s);
        const Scene scene = parseScene(json, "scale.json");
        Accel accel(scene);
        int escapes = 0, throughs = 0;
        for (int i = 0; i < 200; ++i) {
            // Rays toward points on the front cap of the sphere.
            const float a = 0.9f * float(i) / 200.0f, b = float(i) * 2.399f;
            const Vector3f target = s * Vector3f(a * std::cos(b), a * std::sin(b), -4.0f - (1.0f - std::sqrt(1 - a * a)));
            Hit hit;
            REQUIRE(accel.intersect(Ray(Point3f::Zero(), target.normalized()), hit));
            REQUIRE(hit.object == 0);
            // Leaving outward along the normal never hits the sphere again.
            const Ray out(offsetRayOrigin(hit.p, hit.ng, accel.sceneScale()), hit.ng);
            Hit again;
            escapes += !accel.intersect(out, again) || again.object != 0;
            // Entering the sphere, the ray reaches the far side, not the near one.
            const Vector3f in = -hit.ng;
            const Ray inRay(offsetRayOrigin(hit.p, in, accel.sceneScale()), in);
            throughs += accel.intersect(inRay, again) && again.object == 0 && again.t > 1.9f * s;
        }
        CHECK(escapes == 200);
        CHECK(throughs == 200);
    }
}

namespace {

/// Random rays in the scene's bounds (origins uniform inside, directions uniform), and segments between two random
/// points of them, as `trc bench pt`'s raw Embree rays.
std::vector<Ray> randomRays(const Accel &accel, size_t n, bool segments, uint64_t seed) {
    PCG32 rng(seed, 3);
    const Eigen::AlignedBox3f box = accel.bounds();
    auto point = [&] {
        const Vector3f u(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        return Point3f(box.min() + u.cwiseProduct(box.sizes()));
    };
    std::vector<Ray> rays;
    for (size_t i = 0; i < n; ++i) {
        const Point3f o = point();
        if (segments) rays.emplace_back(o, point() - o, 1.0f);
        else rays.emplace_back(o, squareToUniformSphere(Point2f(rng.nextFloat(), rng.nextFloat())));
    }
    return rays;
}

/// Packets of `width` find, for every ray, the hit (object, primitive, distance, point, normals, uv) a single-ray
/// query finds, and the same occlusion; n is no multiple of 16, so every width ends on a partial packet.
void checkPacketsAgainstSingleRays(Accel &accel, int width) {
    accel.setPacketWidth(width);
    const size_t n = 1003;
    const std::vector<Ray> rays = randomRays(accel, n, false, 11), segments = randomRays(accel, n, true, 12);
    std::vector<Hit> hits(n);
    std::vector<uint8_t> found(n), blocked(n);
    accel.intersect(rays.data(), n, hits.data(), found.data());
    accel.occluded(segments.data(), n, sizeof(Ray), blocked.data());
    const float scale = accel.sceneScale();
    size_t hitCount = 0, blockedCount = 0;
    for (size_t i = 0; i < n; ++i) {
        Hit single;
        const bool f = accel.intersect(rays[i], single);
        REQUIRE(bool(found[i]) == f);
        CHECK(bool(blocked[i]) == accel.occluded(segments[i]));
        blockedCount += blocked[i];
        if (!f) continue;
        ++hitCount;
        CHECK(hits[i].object == single.object);
        CHECK(hits[i].prim == single.prim);
        CHECK(std::abs(hits[i].t - single.t) <= 1e-5f * scale);
        CHECK((hits[i].p - single.p).norm() <= 1e-5f * scale);
        CHECK((hits[i].ns - single.ns).norm() <= 1e-5f);
        CHECK((hits[i].uv - single.uv).norm() <= 1e-5f);
    }
    // Both outcomes occur, or the comparison would say little.
    CHECK(hitCount > n / 4);
    CHECK(blockedCount > 10);
    CHECK(blockedCount < n);
}

} // namespace

TEST_CASE("packets of 4, 8 and 16 rays find the hits and occlusions single rays find", "[accel][packets]") {
    // A static scene (one flat BVH), an animated one at a frame between keys (instances, spheres) and flythrough's
    // meshes.
    for (const char *file : {"scenes/cornell-box.json", "scenes/glossy-spheres.json", "scenes/flythrough.json"}) {
        INFO(file);
        const Scene scene = loadScene(test::sourcePath(file));
        Accel accel(scene);
        accel.setFrame(7.5f);
        CHECK((accel.packetWidth() == 4 || accel.packetWidth() == 8 || accel.packetWidth() == 16));
        for (int width : {4, 8, 16}) {
            INFO("width " << width);
            checkPacketsAgainstSingleRays(accel, width);
        }
    }
    const Scene scene = parseScene(kScene, "accel.json");
    Accel accel(scene);
    CHECK_THROWS_AS(accel.setPacketWidth(2), std::invalid_argument);
}
