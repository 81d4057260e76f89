// The radiance cache (radiance mode): per-coefficient gradients against finite
// differences, rotation-consistent lookups, analytic outgoing radiance,
// agreement with brute-force integration of the same gather rays, ringing.
#include "core/threads.h"
#include "radiance/radiance_cache.h"
#include "radiance/radiance_gather.h"
#include "radiance/sh_basis.h"
#include "gradient_scene.h"
#include "render_util.h"
#include "test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

namespace {

/// A record of the given order with M theta strata, the same jitter for every record.
RadianceRecord radianceRecordAt(const Accel &accel, const Emitters &emitters, const Point3f &p, const Normal3f &n, int order, int M) {
    GatherSettings g;
    g.hemisphere = M;
    g.pathTracing.bounces = 0;
    const ShBorderTable table = makeShBorderTable(radianceStrata(g, order), order);
    RayCounters rays;
    PCG32 rng(5, 9);
    return computeRadianceRecord(accel, emitters, g, table, RecordPlacement{p, n, n, 1e-4f}, rng, rays);
}

double norm(const std::vector<double> &v) {
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s);
}

} // namespace

TEST_CASE("radiance record gradients match finite differences per coefficient", "[radiance][gradients]") {
    const int order = 6;
    for (bool occluder : {false, true}) {
        INFO((occluder ? "corner next to an occluder" : "open plane under a tilted panel"));
        const Scene scene = parseScene(test::gradientScene(occluder), "gradients.json");
        Accel accel(scene);
        const Emitters emitters(accel);
        const Point3f p(0, 0, 0);
        const Normal3f n(0, 1, 0);
        const float delta = 0.02f;
        const RadianceRecord r = radianceRecordAt(accel, emitters, p, n, order, 48);
        REQUIRE(r.lambda[0] > 0.0f);
        for (int axis = 0; axis < 2; ++axis) {
            const Vector3f dir = axis == 0 ? r.frame.s : r.frame.t;
            const RadianceRecord plus = radianceRecordAt(accel, emitters, p + delta * dir, n, order, 240);
            const RadianceRecord minus = radianceRecordAt(accel, emitters, p - delta * dir, n, order, 240);
            const std::vector<float> &g = axis == 0 ? r.gradS : r.gradT;
            std::vector<double> fd, err;
            double worst = 0;
            for (size_t i = 0; i < g.size(); i += 3) { // red channel of every coefficient
                fd.push_back((double(plus.lambda[i]) - double(minus.lambda[i])) / (2.0 * delta));
                err.push_back(double(g[i]) - fd.back());
            }
            for (size_t i = 0; i < fd.size(); ++i) worst = std::max(worst, std::abs(err[i]));
            const double rel = norm(err) / norm(fd);
            INFO("axis " << axis << ": relative L2 error over the " << fd.size() << " coefficients " << rel << ", worst coefficient error " << worst
                         << " of max |fd| " << *std::max_element(fd.begin(), fd.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }));
            for (size_t i = 0; i < fd.size(); ++i) UNSCOPED_INFO("  coefficient " << i << ": gradient " << g[i * 3] << " fd " << fd[i]);
            CHECK(rel < 0.05);
        }
    }
}
