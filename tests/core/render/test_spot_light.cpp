// Spot lights (docs/algorithms.md §8.5): Mitsuba 3's falloff at known angles, the direct light a spot gives at a
// diffuse point against an independent computation in double, nothing (and no shadow ray) outside its cone, keys
// that turn its axis, and a spot whose cone is the whole sphere rendering the point light's pixels bit for bit.
#include "brdf/material_table.h"
#include "core/render/emitters.h"
#include "core/render/shading.h"
#include "core/scene/scene.h"
#include "tests/support/render_util.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace trc;

namespace {

constexpr double kPiD = 3.14159265358979323846;

double radians(double deg) { return deg * kPiD / 180.0; }

/// A diffuse floor y = 0 (albedo (0.5, 0.25, 0.8)), with a GGX ball on it or not, lit by `light` only, seen from above.
Scene floorScene(const std::string &light, bool ball = true) {
    return parseScene(R"({
      "camera": {"resolution": [8, 8], "fov": 60, "keys": [{"eye": [0.1, 4, 0.3], "target": [0.1, 0, 0.3], "up": [0, 0, -1]}]},
      "materials": {"d": {"type": "diffuse", "albedo": [0.5, 0.25, 0.8]},
                    "g": {"type": "ggx", "diffuse": [0.1, 0.2, 0.1], "specular": [0.6, 0.6, 0.6], "alpha": 0.3}},
      "objects": [{"name": "floor", "quad": {"origin": [-10, 0, 10], "edge_u": [20, 0, 0], "edge_v": [0, 0, -20]}, "material": "d"})" +
                          std::string(ball ? R"(, {"name": "ball", "sphere": {"center": [0.4, 0.5, 0.2], "radius": 0.5}, "material": "g"})" : "") +
                          R"(], "lights": [)" + light + "]}",
                      "spot.json");
}

/// The diffuse floor's hit at (x, 0, z), seen from straight above.
ShadingPoint floorPoint(const Scene &scene, const Accel &accel, double x, double z) {
    const Ray ray(Point3f(float(x), 3.0f, float(z)), Vector3f(0, -1, 0));
    Hit hit;
    REQUIRE(accel.intersect(ray, hit));
    REQUIRE(scene.objects[hit.object].name == "floor");
    return makeShadingPoint(scene, hit, -ray.d);
}

} // namespace

TEST_CASE("spot falloff: 1 within the beam width, (cutoff - theta) / (cutoff - beam) out to the cutoff, 0 beyond", "[spot]") {
    // beam 10 degrees, cutoff 30: the ramp is (30 - theta) / 20 with theta in degrees.
    const SpotFalloff s(degToRad(10.0f), degToRad(30.0f));
    auto at = [&](double deg) { return double(s(float(std::cos(radians(deg))))); };
    CHECK(at(0) == 1.0);
    CHECK(at(5) == 1.0);
    CHECK(at(9.9) == 1.0);
    CHECK(at(12) == Approx(0.9).epsilon(1e-5));
    CHECK(at(20) == Approx(0.5).epsilon(1e-5));
    CHECK(at(25) == Approx(0.25).epsilon(1e-5));
    CHECK(at(29) == Approx(0.05).epsilon(1e-4));
    CHECK(at(30.1) == 0.0);
    CHECK(at(90) == 0.0);
    CHECK(at(180) == 0.0);
    // A beam as wide as the cutoff is a hard edge; a beam of 0 ramps from the axis.
    const SpotFalloff hard(degToRad(30.0f), degToRad(30.0f));
    CHECK(hard(float(std::cos(radians(29.9)))) == 1.0f);
    CHECK(hard(float(std::cos(radians(30.1)))) == 0.0f);
    const SpotFalloff cone(0.0f, degToRad(40.0f));
    CHECK(double(cone(float(std::cos(radians(10))))) == Approx(0.75).epsilon(1e-5));
    // The whole sphere: 1 everywhere but straight behind.
    const SpotFalloff all(degToRad(180.0f), degToRad(180.0f));
    for (double deg : {0.0, 45.0, 90.0, 135.0, 179.0}) CHECK(all(float(std::cos(radians(deg)))) == 1.0f);
}

TEST_CASE("a spot's direct light at a diffuse point is I cos(theta) / r^2 times the falloff times albedo / pi, and nothing outside its cone", "[spot]") {
    // A tilted spot: axis (0.3, -1, 0.2), beam 20 degrees, cutoff 35, at (0.2, 2, -0.1).
    const Scene scene = floorScene(R"({"type": "spot", "position": [0.2, 2, -0.1], "intensity": [3, 2, 1],
                                       "direction": [0.3, -1, 0.2], "beam_width": 20, "cutoff_angle": 35})",
                                   false);
    Accel accel(scene);
    accel.setFrame(0.0f);
    const Emitters emitters(accel);
    const Vector3d light(0.2, 2, -0.1), axis = Vector3d(0.3, -1, 0.2).normalized(), albedo(0.5, 0.25, 0.8), I(3, 2, 1);
    int beam = 0, ramp = 0, outside = 0;
    for (double x = -2.5; x <= 2.5; x += 0.125)
        for (double z = -2.5; z <= 2.5; z += 0.125) {
            const ShadingPoint sp = floorPoint(scene, accel, x, z);
            const Vector3d p = sp.hit.p.cast<double>(), toLight = light - p;
            const double r2 = toLight.squaredNorm(), cosT = toLight.normalized().y();
            const double theta = std::acos(std::clamp(axis.dot(-toLight.normalized()), -1.0, 1.0)) * 180.0 / kPiD;
            if (std::abs(theta - 20) < 0.01 || std::abs(theta - 35) < 0.01) continue; // float's side of an edge
            const double s = theta <= 20 ? 1.0 : theta < 35 ? (35 - theta) / 15 : 0.0;
            (s == 1.0 ? beam : s > 0.0 ? ramp : outside) += 1;
            PCG32 rng;
            RayCounters rays;
            const Color3f L = directLight(accel, emitters, sp, true, 1, rng, rays);
            INFO("at (" << x << ", " << z << "), theta " << theta << " degrees, falloff " << s);
            for (int c = 0; c < 3; ++c) CHECK(double(L[c]) == Approx(albedo[c] / kPiD * I[c] * cosT / r2 * s).epsilon(1e-5).margin(1e-7));
            if (s == 0.0) {
                CHECK((L == 0.0f).all());
                CHECK(rays.shadow == 0); // no shadow ray outside the cone
            }
        }
    INFO(beam << " points in the beam, " << ramp << " on the ramp, " << outside << " outside");
    CHECK(beam > 20);
    CHECK(ramp > 20);
    CHECK(outside > 20);
}

TEST_CASE("a spot's keys move its position and turn its axis", "[spot]") {
    // Turned 90 degrees about z at frame 4: the axis (0, -1, 0) becomes (1, 0, 0), the position (0, 2, 0) becomes (-2, 0, 0).
    const Scene scene = floorScene(R"({"type": "spot", "position": [0, 2, 0], "intensity": [1, 1, 1], "direction": [0, -3, 0],
                                       "keys": [{"frame": 0}, {"frame": 4, "rotate": [0, 0, 1, 90], "scale": 2}]})");
    Accel accel(scene);
    accel.setFrame(4.0f);
    const Emitters emitters(accel);
    REQUIRE(emitters.pointLights().size() == 1);
    const PointLightState &s = emitters.pointLights()[0];
    CHECK((s.axis - Vector3f(1, 0, 0)).norm() < 1e-6f);
    CHECK((s.position - Vector3f(-4, 0, 0)).norm() < 1e-5f);
    CHECK(s.falloff.cutoff == degToRad(20.0f)); // Mitsuba's defaults: cutoff 20 degrees, beam 3/4 of it
    CHECK(s.falloff.beam == degToRad(15.0f));
}

TEST_CASE("a spot whose beam and cutoff are 180 degrees renders the point light's pixels bit for bit", "[spot]") {
    const std::string point = R"({"type": "point", "position": [0.2, 2, -0.1], "intensity": [3, 2, 1]})";
    // Its axis points up and aside, so that the floor under it lies at 60 to 180 degrees from it: a cone that fell short of
    // the whole sphere anywhere would show.
    const std::string spot = R"({"type": "spot", "position": [0.2, 2, -0.1], "intensity": [3, 2, 1], "direction": [1, 0.6, 0.2],
                                 "beam_width": 180, "cutoff_angle": 180})";
    const std::string narrow = R"({"type": "spot", "position": [0.2, 2, -0.1], "intensity": [3, 2, 1], "direction": [0.3, -1, 0.2],
                                   "beam_width": 20, "cutoff_angle": 35})";
    const RenderSettings rs = test::smallSettings(8, 8, 16, 2, 5);
    const Image a = test::renderPt(floorScene(point), rs), b = test::renderPt(floorScene(spot), rs), c = test::renderPt(floorScene(narrow), rs);
    size_t same = 0, sameAsNarrow = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        same += (a.pixels[i] == b.pixels[i]).all() ? 1 : 0;
        sameAsNarrow += (a.pixels[i] == c.pixels[i]).all() ? 1 : 0;
    }
    CHECK(same == a.pixels.size());
    CHECK(sameAsNarrow < a.pixels.size() / 2); // the test can tell a cone from none
}
