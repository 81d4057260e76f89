// The irradiance cache (diffuse mode): weights, gradients against finite
// differences, neighbor clamping, the octree against brute force, the
// furnace, determinism across thread counts and scale invariance.
#include "core/util/threads.h"
#include "brdf/material_table.h"
#include "tests/support/cache_render.h"
#include "radiance/irradiance/irradiance_cache.h"
#include "radiance/cache/hemisphere.h"
#include "radiance/cache/weights.h"
#include "tests/support/gradient_scene.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

using namespace trc;

namespace {

IrradianceRecord recordAt(const Point3f &p, const Normal3f &n, float radius) {
    IrradianceRecord r;
    r.p = p;
    r.n = n;
    r.radius = r.unclampedRadius = radius;
    r.rMin = 0.0f;
    r.rMax = 1e30f;
    return r;
}

/// A record with M theta strata (the finite differences use many strata, so their
/// E is free of the discretisation error that would swamp a difference over 2 delta).
IrradianceRecord gradientRecord(const Accel &accel, const Emitters &emitters, const Point3f &p, const Normal3f &n, int M = 48) {
    GatherSettings g;
    g.hemisphere = M;
    g.pathTracing.bounces = 0;
    RayCounters rays;
    PCG32 rng(5, 9); // the same jitter for every record: finite differences see no noise
    return computeIrradianceRecord({accel, emitters, g}, RecordPlacement{p, n, n, 1e-4f}, rng, rays);
}

double relativeError(const Vector3f &a, const Vector3f &b) { return (a - b).norm() / std::max(1e-12f, b.norm()); }

} // namespace

TEST_CASE("irradiance weights: values, monotonicity and rejection", "[irradiance][weights]") {
    const IrradianceRecord r = recordAt(Point3f(0, 0, 0), Normal3f(0, 0, 1), 2.0f);
    const float kappa = 2.0f;
    CHECK(weightKappaMax(r.p, r.n, r, kappa) == Approx(1.0f));
    CHECK(weightKappaMax(Point3f(0.5f, 0, 0), r.n, r, kappa) == Approx(0.5f)); // 1 - 2 * 0.5/2
    CHECK(weightKappaMax(Point3f(1.0f, 0, 0), r.n, r, kappa) == Approx(0.0f).margin(1e-6));
    float last = 2.0f;
    for (float d = 0.0f; d < 1.2f; d += 0.1f) {
        const float w = weightKappaMax(Point3f(d, 0, 0), r.n, r, kappa);
        CHECK(w < last);
        last = w;
    }
    last = 2.0f;
    for (float deg = 0.0f; deg < 12.0f; deg += 1.0f) {
        const Normal3f n(std::sin(degToRad(deg)), 0, std::cos(degToRad(deg)));
        const float w = weightKappaMax(r.p, n, r, 1.0f);
        CHECK(w < last);
        last = w;
    }
    // kappa = 1 reaches zero at a normal divergence of 10 degrees.
    CHECK(weightKappaMax(r.p, Normal3f(std::sin(degToRad(10.0f)), 0, std::cos(degToRad(10.0f))), r, 1.0f) == Approx(0.0f).margin(1e-3));
    // Ward: infinite on the record, capped; threshold 1/a subtracted.
    CHECK(std::isfinite(weightWard(r.p, r.n, r, 0.5f)));
    CHECK(weightWard(Point3f(1.0f, 0, 0), r.n, r, 0.5f) == Approx(0.0f).margin(1e-6)); // 1/(1/2) - 2
    // A record above the query point's tangent plane is "in front"; one below is not.
    CHECK(inFront(Point3f(0, 0, -0.5f), r.n, r));
    CHECK_FALSE(inFront(Point3f(0, 0, 0.5f), r.n, r));
    CHECK_FALSE(inFront(Point3f(1, 0, 0), r.n, r));
}

TEST_CASE("a record of radius 0 covers nothing: both weights are 0 on and off the record, not NaN, Inf or the cap", "[irradiance][weights]") {
    // A zero radius (a pixel footprint of 0, an object scaled to 0) must not divide by zero (docs/algorithms.md §5.2, §5.3).
    const IrradianceRecord r = recordAt(Point3f(0, 0, 0), Normal3f(0, 0, 1), 0.0f);
    for (const Point3f &p : {r.p, Point3f(0.5f, 0, 0)}) {
        const float kappaMax = weightKappaMax(p, r.n, r, 1.0f), ward = weightWard(p, r.n, r, 0.5f);
        INFO("query at " << p.transpose() << ": kappa-max weight " << kappaMax << ", Ward weight " << ward);
        CHECK(kappaMax == 0.0f);
        CHECK(ward == 0.0f);
    }
}

TEST_CASE("a NaN distance ratio or normal gives both weights 0, never Ward's cap of 1e6", "[irradiance][weights][nan]") {
    // docs/algorithms.md §5.2, §5.3: a NaN query point, record position, radius (Inf / Inf) or normal is no evidence that
    // the query sits on the record; the record is not used (value <= 0), and nothing NaN reaches the weight sum.
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const IrradianceRecord r = recordAt(Point3f(0, 0, 0), Normal3f(0, 0, 1), 1.0f);
    const IrradianceRecord farInf = recordAt(Point3f(inf, 0, 0), Normal3f(0, 0, 1), inf); // |p - p_i| / R_i = Inf / Inf
    const IrradianceRecord badNormal = recordAt(Point3f(0, 0, 0), Normal3f(nan, 0, 1), 1.0f);
    const struct {
        const char *what;
        Point3f p;
        const IrradianceRecord &record;
    } cases[] = {{"NaN query point", Point3f(nan, 0, 0), r}, {"Inf / Inf distance ratio", Point3f(1, 0, 0), farInf}, {"NaN record normal", r.p, badNormal}};
    for (const auto &c : cases) {
        const float kappaMax = weightKappaMax(c.p, Normal3f(0, 0, 1), c.record, 1.0f), ward = weightWard(c.p, Normal3f(0, 0, 1), c.record, 0.5f);
        INFO(c.what << ": kappa-max weight " << kappaMax << ", Ward weight " << ward);
        CHECK(kappaMax == 0.0f);
        CHECK(ward == 0.0f);
    }
}

namespace {

/// Cosine strata of M rows seeing radiance 1 + x + 2 y (local direction) at distance 1, but for one stratum at distance 0.
HemisphereStrata strataWithOneAtDistanceZero(int M) {
    HemisphereStrata h(M, phiDivisions(M));
    PCG32 rng(3, 7);
    stratifiedDirections(h, rng);
    for (size_t i = 0; i < h.dirs.size(); ++i) {
        h.radiance[i] = Color3f::Constant(1.0f + h.dirs[i].x() + 2.0f * h.dirs[i].y());
        h.distance[i] = 1.0f;
    }
    h.distance[h.index(M / 2, 3)] = 0.0f;
    return h;
}

} // namespace

TEST_CASE("a gather ray that hits at distance 0 leaves the record's gradients finite", "[irradiance][gradients]") {
    // Hit distances are floored at the pixel footprint, which is 0 at the camera's eye: a border at distance 0 would divide
    // the translational gradient by zero (docs/algorithms.md §3.3). The harmonic mean distance has a finite limit, 0.
    const HemisphereStrata h = strataWithOneAtDistanceZero(8);
    const HemisphereEstimate est = estimateHemisphere(h);
    INFO("translational gradient\n" << est.translationalGradient << "\nrotational gradient\n" << est.rotationalGradient);
    CHECK(est.translationalGradient.allFinite());
    CHECK(est.rotationalGradient.allFinite());
    CHECK(est.harmonicMeanDistance == 0.0f);
    CHECK(est.minHitDistance == 0.0f);
}

TEST_CASE("irradiance translational and rotational gradients match finite differences", "[irradiance][gradients]") {
    for (bool occluder : {false, true}) {
        INFO((occluder ? "corner next to an occluder" : "open plane under a tilted panel"));
        const Scene scene = parseScene(test::gradientScene(occluder), "gradients.json");
        Accel accel(scene);
        const Emitters emitters(accel);
        const Point3f p(0, 0, 0);
        const Normal3f n(0, 1, 0);
        const float delta = 0.02f;
        const int fineM = 320; // 320 x 1005 strata for the finite differences
        const IrradianceRecord r = gradientRecord(accel, emitters, p, n);
        REQUIRE(r.E.x() > 0.0f);
        // Translation along x and z (the tangent plane).
        Vector3f fd = Vector3f::Zero();
        for (int a : {0, 2}) {
            Vector3f step = Vector3f::Zero();
            step[a] = delta;
            const float plus = gradientRecord(accel, emitters, p + step, n, fineM).E.x(), minus = gradientRecord(accel, emitters, p - step, n, fineM).E.x();
            fd[a] = (plus - minus) / (2.0f * delta);
        }
        const Vector3f grad = r.translationalGradient.col(0);
        INFO("translational: finite differences " << fd.transpose() << ", gradient " << grad.transpose());
        CHECK(std::abs(grad.y()) < 1e-5f);
        CHECK(relativeError(grad, fd) < 0.05); // 48 x 151 strata for the gradient
        // Rotation of the normal about x and z: dE = (n_i x n) . grad_r.
        Vector3f fdRot = Vector3f::Zero();
        for (int a : {0, 2}) {
            Vector3f axis = Vector3f::Zero();
            axis[a] = 1.0f;
            const Normal3f np = Eigen::AngleAxisf(delta, axis) * n, nm = Eigen::AngleAxisf(-delta, axis) * n;
            fdRot[a] = (gradientRecord(accel, emitters, p, np, fineM).E.x() - gradientRecord(accel, emitters, p, nm, fineM).E.x()) / (2.0f * delta);
        }
        const Vector3f rot = r.rotationalGradient.col(0);
        INFO("rotational: finite differences " << fdRot.transpose() << ", gradient " << rot.transpose());
        CHECK(relativeError(rot, fdRot) < 0.05);
    }
}

TEST_CASE("neighbor clamping on hand-built records", "[irradiance][clamping]") {
    IrradianceRecord fresh = recordAt(Point3f(0, 0, 0), Normal3f(0, 0, 1), 5.0f);
    IrradianceRecord old = recordAt(Point3f(1, 0, 0), Normal3f(0, 0, 1), 0.5f);
    neighborClamp(fresh, old);
    CHECK(fresh.unclampedRadius == Approx(1.5f)); // min(5, 0.5 + 1)
    CHECK(old.unclampedRadius == Approx(0.5f));   // min(0.5, 1.5 + 1)
    CHECK(fresh.radius == Approx(1.5f));
    // The screen-space clamp applies after: rMin lifts a clamped radius back up.
    IrradianceRecord a = recordAt(Point3f(0, 0, 0), Normal3f(0, 0, 1), 4.0f), b = recordAt(Point3f(0.1f, 0, 0), Normal3f(0, 0, 1), 0.1f);
    a.rMin = 1.0f;
    neighborClamp(a, b);
    CHECK(a.unclampedRadius == Approx(0.2f));
    CHECK(a.radius == Approx(1.0f));
    // Through the cache: inserting records shrinks the neighbours' radii.
    IrradianceCache cache(Eigen::AlignedBox3f(Point3f(-10, -10, -10), Point3f(10, 10, 10)), CacheSettings());
    cache.insert(recordAt(Point3f(0, 0, 0), Normal3f(0, 0, 1), 3.0f));
    cache.insert(recordAt(Point3f(2, 0, 0), Normal3f(0, 0, 1), 0.25f));
    CHECK(cache.records()[0].radius == Approx(2.25f));
    CHECK(cache.records()[1].radius == Approx(0.25f));
}

TEST_CASE("record octree lookups see every record whose extent holds the point", "[irradiance][octree]") {
    PCG32 rng(3, 3);
    const Eigen::AlignedBox3f box(Point3f(-1, -1, -1), Point3f(1, 1, 1));
    RecordOctree tree(box);
    std::vector<Point3f> centres;
    std::vector<float> reach;
    for (uint32_t i = 0; i < 3000; ++i) {
        centres.emplace_back(2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1);
        reach.push_back(0.002f + 0.3f * std::pow(rng.nextFloat(), 3.0f));
        tree.insert(i, centres.back(), reach.back());
    }
    for (int q = 0; q < 2000; ++q) {
        const Point3f p(2.2f * rng.nextFloat() - 1.1f, 2.2f * rng.nextFloat() - 1.1f, 2.2f * rng.nextFloat() - 1.1f);
        std::multiset<uint32_t> seen;
        tree.lookup(p, [&](uint32_t id) { seen.insert(id); });
        for (uint32_t i = 0; i < centres.size(); ++i) {
            if ((centres[i] - p).norm() < reach[i]) {
                INFO("record " << i << " query " << p.transpose());
                CHECK(seen.count(i) == 1);
            }
        }
        for (uint32_t id : seen) {
            CHECK(seen.count(id) == 1); // each record at most once on the path
            CHECK((centres[id] - p).norm() <= reach[id] * 1.0001f); // and only records whose extent holds p
        }
        const float radius = 0.2f * rng.nextFloat();
        const std::vector<uint32_t> ball = tree.queryBall(p, radius);
        for (uint32_t i = 0; i < centres.size(); ++i)
            if ((centres[i] - p).norm() < radius) CHECK(std::binary_search(ball.begin(), ball.end(), i));
    }
}

TEST_CASE("a cache lookup weighs exactly the records a scan of every record finds usable", "[irradiance][octree]") {
    // Records of many radii, unclamped radii up to 4x larger (as the screen-space clamp leaves them), normals
    // within 4 degrees of +z, inserted with neighbor clamping; queries near and between them. The octree may
    // only skip records whose weight is 0, for every accuracy, both weights and lookup spreads below, at and above 1
    // (the reach is max(1, s) R a, docs/algorithms.md §5.5, §5.7); placement's coverage sums the weights at spread 1.
    for (const WeightKind kind : {WeightKind::KappaMax, WeightKind::Ward})
        for (const float accuracy : {0.5f, 1.0f, 2.0f})
            for (const float spread : {0.7f, 1.0f, 1.5f}) {
                CacheSettings settings;
                settings.accuracy = accuracy;
                settings.weight = kind;
                settings.lookupSpread = spread;
                IrradianceCache cache(Eigen::AlignedBox3f(Point3f(-1, -1, -1), Point3f(1, 1, 1)), settings);
                PCG32 rng(7, uint64_t(accuracy * 10) + 100 * int(kind));
                auto normal = [&] {
                    const Vector3f v(0.1f * rng.nextFloat() - 0.05f, 0.1f * rng.nextFloat() - 0.05f, 1.0f);
                    return Normal3f(v.normalized());
                };
                for (int i = 0; i < 800; ++i) {
                    IrradianceRecord r = recordAt(Point3f(2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1, 0.1f * rng.nextFloat()), normal(),
                                                  0.01f + 0.2f * std::pow(rng.nextFloat(), 2.0f));
                    r.unclampedRadius = r.radius * (1.0f + 3.0f * rng.nextFloat());
                    r.rMax = r.radius;
                    cache.insert(r);
                }
                long usable = 0;
                for (int q = 0; q < 3000; ++q) {
                    const Point3f p(2.2f * rng.nextFloat() - 1.1f, 2.2f * rng.nextFloat() - 1.1f, 0.1f * rng.nextFloat());
                    const Normal3f n = normal();
                    std::vector<std::pair<uint32_t, float>> seen, scan;
                    cache.forEachUsable(p, n, [&](uint32_t id, const IrradianceRecord &, float w) { seen.emplace_back(id, w); });
                    float coverage = 0.0f;
                    for (uint32_t i = 0; i < cache.records().size(); ++i) {
                        const float w = cache.weight(p, n, cache.records()[i], spread);
                        if (w > 0.0f) scan.emplace_back(i, w);
                        coverage += std::max(0.0f, cache.weight(p, n, cache.records()[i]));
                    }
                    std::sort(seen.begin(), seen.end());
                    INFO("accuracy " << accuracy << " spread " << spread << " query " << p.transpose());
                    CHECK(seen == scan);
                    CHECK(cache.weightSum(p, n) == Approx(coverage).epsilon(1e-5).margin(1e-6));
                    usable += long(scan.size());
                }
                CHECK(usable > 150); // the queries do meet records (196 at accuracy 0.5 with Ward weights and spread 0.7, up to thousands)
            }
}

namespace {

FrameResult renderDiffuse(const Scene &scene, int threads, int size, int spp, int bounces, std::vector<IrradianceRecord> *records = nullptr,
                          float accuracy = 1.0f) {
    CacheModeSettings cs;
    cs.cache.accuracy = accuracy;
    FrameRecords out;
    FrameResult result = test::renderCacheMode(scene, false, 0, test::smallSettings(size, size, spp, bounces), cs, threads, &out);
    if (records) *records = out.irradiance;
    return result;
}

} // namespace

TEST_CASE("diffuse mode is bit-identical with 1 and 2 threads", "[irradiance][determinism]") {
    const Scene scene = loadScene(test::sourcePath("scenes/cornell-box.json"));
    const FrameResult a = renderDiffuse(scene, 1, 40, 2, 2), b = renderDiffuse(scene, 2, 40, 2, 2);
    size_t differing = 0;
    for (size_t i = 0; i < a.image.pixels.size(); ++i) differing += !(a.image.pixels[i] == b.image.pixels[i]).all();
    CHECK(differing == 0);
    CHECK(a.rays.indirect == b.rays.indirect);
}

// The furnace of test_path_tracer.cpp: the shell's radiance is a r^2 sum_{k=0..B} q^k,
// q = a (1 - r^2), and the cache's part is the k >= 1 terms; by symmetry E is uniform.
TEST_CASE("diffuse mode in the furnace matches the geometric series", "[irradiance][furnace]") {
    const float a = 0.7f, r = 0.25f;
    char json[1024];
    std::snprintf(json, sizeof json, R"({"camera": {"fov": 30, "keys": [{"eye": [0, 0, 0.5], "target": [0, 0, 2]}]},
      "materials": {"wall": {"type": "diffuse", "albedo": [%g, %g, %g]}, "lamp": {"type": "emitter", "radiance": [1, 1, 1]}},
      "objects": [{"name": "shell", "sphere": {"radius": 1}, "material": "wall"}, {"name": "lamp", "sphere": {"radius": %g}, "material": "lamp"}]})",
                  a, a, a, r);
    const Scene scene = parseScene(json, "furnace.json");
    const int bounces = 4;
    std::vector<IrradianceRecord> records;
    const FrameResult fr = renderDiffuse(scene, 2, 24, 16, bounces, &records, 0.5f); // a = 0.5: enough records for their statistics
    double expected = 0.0, q = a * (1.0 - r * r);
    for (int k = 0; k <= bounces; ++k) expected += a * r * r * std::pow(q, k);
    double mean = 0.0;
    for (const Color3f &c : fr.image.pixels) mean += luminance(c);
    mean /= double(fr.image.pixels.size());
    INFO("mean " << mean << ", expected " << expected << ", records " << records.size());
    REQUIRE(records.size() >= 8);
    CHECK(mean == Approx(expected).epsilon(0.02));
    // Each record's E is a Monte Carlo estimate (456 gather paths); their mean and its
    // standard error against the indirect irradiance pi L_indirect / a.
    double sum = 0.0, sum2 = 0.0;
    for (const IrradianceRecord &rec : records) {
        sum += rec.E.x();
        sum2 += double(rec.E.x()) * rec.E.x();
    }
    const double n = double(records.size()), m = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - m * m) / (n - 1));
    const double indirect = kPi * (expected - a * r * r) / a;
    INFO("record E " << m << " +- " << se << ", expected " << indirect);
    CHECK(std::abs(m - indirect) < 4.0 * se + 0.01 * indirect);
}

// docs/algorithms.md §5.7. In the furnace the indirect irradiance is the same everywhere on the shell, so whatever
// varies across the shell's lookups is the records' own noise (each is a 456-path estimate) and the interpolation's
// artefacts. Placement ignores the lookup spread, so both caches hold the very same records: only the blend differs.
// The shell is large and the camera near it, so the patch it sees is nearly flat: the records' reach is set by
// their distance term there, as on the walls of a room.
TEST_CASE("in the furnace, a wider lookup spread averages the records' noise", "[irradiance][furnace][spread]") {
    const float a = 0.7f, shell = 10.0f, r = 0.25f * shell;
    char json[1024];
    std::snprintf(json, sizeof json, R"({"camera": {"fov": 60, "keys": [{"eye": [0, 0, 8], "target": [0, 0, 20]}]},
      "materials": {"wall": {"type": "diffuse", "albedo": [%g, %g, %g]}, "lamp": {"type": "emitter", "radiance": [1, 1, 1]}},
      "objects": [{"name": "shell", "sphere": {"radius": %g}, "material": "wall"}, {"name": "lamp", "sphere": {"radius": %g}, "material": "lamp"}]})",
                  a, a, a, shell, r);
    const Scene scene = parseScene(json, "furnace.json");
    std::vector<IrradianceRecord> records;
    renderDiffuse(scene, 2, 64, 1, 2, &records, 0.5f);
    REQUIRE(records.size() >= 30);
    // Lookups on the part of the shell the records cover: each record's position moved by up to 0.3 across the view.
    PCG32 rng(3, 4);
    std::vector<Point3f> queries;
    for (const IrradianceRecord &rec : records)
        for (int k = 0; k < 20; ++k) {
            const Vector3f jitter(0.6f * rng.nextFloat() - 0.3f, 0.6f * rng.nextFloat() - 0.3f, 0.0f);
            queries.push_back(Point3f(shell * (rec.p + jitter).normalized()));
        }
    auto spreadOfLookups = [&](float spread, double &mean) {
        CacheSettings settings;
        settings.lookupSpread = spread;
        IrradianceCache cache(Eigen::AlignedBox3f(Point3f::Constant(-shell), Point3f::Constant(shell)), settings);
        for (const IrradianceRecord &rec : records) cache.insert(rec, false);
        double sum = 0.0, sum2 = 0.0;
        int n = 0;
        for (const Point3f &p : queries) {
            const Interpolation in = cache.interpolate(p, Normal3f(-p.normalized()));
            if (!(in.weightSum > 0.0f)) continue;
            sum += in.E.x();
            sum2 += double(in.E.x()) * in.E.x();
            ++n;
        }
        mean = sum / n;
        return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    };
    double mean1 = 0.0, mean15 = 0.0;
    const double sd1 = spreadOfLookups(1.0f, mean1), sd15 = spreadOfLookups(1.5f, mean15);
    INFO(records.size() << " records; spread 1: E " << mean1 << " +- " << sd1 << "; spread 1.5: E " << mean15 << " +- " << sd15);
    CHECK(sd15 < 0.8 * sd1);
    CHECK(mean15 == Approx(mean1).epsilon(0.01)); // the same estimate, only smoother
}

TEST_CASE("diffuse mode gives finite, non-negative pixels on every shipped scene", "[irradiance][hard]") {
    for (const auto &e : std::filesystem::directory_iterator(test::sourcePath("scenes"))) {
        if (e.path().extension() != ".json") continue;
        INFO(e.path().string());
        const Scene scene = loadScene(e.path().string());
        const FrameResult fr = renderDiffuse(scene, 2, 24, 1, 2);
        CHECK(fr.invalidSamples == 0);
        for (const Color3f &c : fr.image.pixels) REQUIRE((isFinite(c) && (c >= 0.0f).all()));
    }
}
