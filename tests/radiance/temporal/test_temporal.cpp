// Temporal radiance caching: the lifespan formula and its hard cases.
#include "tests/support/cache_render.h"
#include "brdf/material_table.h"
#include "radiance/temporal/reprojection.h"
#include "radiance/temporal/record_store.h"
#include "radiance/temporal/temporal_record.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"
#include "radiance/temporal/temporal.h"
#include "radiance/irradiance/irradiance_cache.h"
#include "radiance/glossy/radiance_cache.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>

using namespace trc;

TEST_CASE("lifespan: Gautron et al.'s n = clamp(floor(a^t / |tau - 1|), 1, dt_max) and its hard cases", "[temporal][lifespan]") {
    CHECK(lifespan(0.01, 0.1, 20) == 10);
    CHECK(lifespan(0.03, 0.1, 20) == 3);
    CHECK(lifespan(0.2, 0.1, 20) == 1);   // changes faster than a^t in one frame: at least the frame of creation
    CHECK(lifespan(0.001, 0.1, 20) == 20); // capped at dt_max
    CHECK(lifespan(0.0, 0.1, 20) == 20);   // tau = 1 exactly: dt_max
    CHECK(lifespan(std::numeric_limits<double>::quiet_NaN(), 0.1, 20) == 1);
    CHECK(lifespan(HUGE_VAL, 0.1, 20) == 1);
    // temporalChange: the floor keeps dark records finite.
    const double f = 1e-3;
    CHECK(temporalChange(1.0, 1.0, f) == 0.0);
    CHECK(temporalChange(1.0, 1.1, f) == Approx(0.1 / (1.0 + f)));
    CHECK(temporalChange(0.0, 0.0, f) == 0.0);        // E(t) = 0 and E(t+1) = 0: dark stays dark, lifespan dt_max
    CHECK(lifespan(temporalChange(0.0, 0.0, f), 0.1, 20) == 20);
    CHECK(std::isfinite(temporalChange(0.0, 1.0, f))); // E(t) = 0, light arrives: huge change, lifespan 1
    CHECK(lifespan(temporalChange(0.0, 1.0, f), 0.1, 20) == 1);
    CHECK(temporalChange(1.0, 0.0, f) == Approx(1.0).epsilon(1e-2)); // E(t+1) = 0: the light goes away
    CHECK(lifespan(temporalChange(1.0, 0.0, f), 0.1, 20) == 1);
    // coefficientChange: relative L2 change.
    CHECK(coefficientChange({3.0f, 4.0f}, {3.0f, 4.0f}, 0.0) == 0.0);
    CHECK(coefficientChange({3.0f, 4.0f}, {3.0f, 4.5f}, 0.0) == Approx(0.1));
    CHECK(coefficientChange({0.0f, 0.0f}, {0.0f, 0.0f}, 0.0) == 0.0);
    CHECK(std::isfinite(coefficientChange({0.0f, 0.0f}, {1.0f, 0.0f}, 1e-6)));
    // bandChange: band 0 holds 10 (one channel), band 1 a unit lobe along y that turns to z: the norm of the whole
    // vector and of each band stay, the L2 change is sqrt(2)/sqrt(101), band 1's own change sqrt(2)/1.
    std::vector<float> before(12, 0.0f), after(12, 0.0f);
    before[0] = after[0] = 10.0f;
    before[3 * 1] = 1.0f; // (l, m) = (1, -1), red
    after[3 * 2] = 1.0f;  // (1, 0), red
    CHECK(coefficientChange(before, after, 0.0) == Approx(std::sqrt(2.0) / std::sqrt(101.0)));
    CHECK(bandChange(before, after, 2, 0.0) == Approx(std::sqrt(2.0)));
    CHECK(bandChange(before, before, 2, 0.0) == 0.0);
    // The floor bounds a dark band's share: band 1 empty before, 1 after, with floor 0.5: 1 / 0.5.
    std::vector<float> dark = before;
    dark[3] = 0.0f;
    CHECK(bandChange(dark, after, 2, 0.5) == Approx(2.0));
    CHECK(lifespan(bandChange({std::nanf(""), 0, 0}, {1, 0, 0}, 1, 0.0), 0.1, 20) == 1);
}

TEST_CASE("a NaN or Inf light in a record or its estimate gives lifespan 1, never a long life", "[temporal][lifespan][nan]") {
    // docs/algorithms.md §1.2, 1.3, 1.7: lifespan() gives 1 to a NaN change; the changes must not turn NaN into "no change".
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = HUGE_VAL, f = 1e-3;
    for (const auto &[y0, y1] : {std::pair{nan, 0.0}, std::pair{0.0, nan}, std::pair{nan, nan}, std::pair{nan, 1.0}, std::pair{inf, 1.0}, std::pair{1.0, inf}}) {
        INFO("y0 " << y0 << ", y1 " << y1 << ": change " << temporalChange(y0, y1, f));
        CHECK(lifespan(temporalChange(y0, y1, f), 0.1, 20) == 1);
    }
    const float fnan = std::numeric_limits<float>::quiet_NaN(), finf = std::numeric_limits<float>::infinity();
    const std::vector<float> ok = {1.0f, 0.5f};
    for (const std::vector<float> &bad : {std::vector<float>{fnan, 0.5f}, std::vector<float>{1.0f, finf}}) {
        INFO("coefficients " << bad[0] << ", " << bad[1] << ": change " << coefficientChange(bad, ok, f) << " from, " << coefficientChange(ok, bad, f) << " to");
        CHECK(lifespan(coefficientChange(bad, ok, f), 0.1, 20) == 1);
        CHECK(lifespan(coefficientChange(ok, bad, f), 0.1, 20) == 1);
    }
}

namespace {

/// M x N uniform strata about +z whose every stratum sees a point at distance 2 along its centre direction.
std::vector<MovedStratum> pointsAtCentres(const StrataLayout &layout) {
    std::vector<MovedStratum> m;
    for (int j = 0; j < layout.M; ++j)
        for (int k = 0; k < layout.N; ++k) {
            MovedStratum s;
            s.hit = true;
            s.next = 2.0f * strataDirection(layout, j, k).cast<float>();
            s.radiance = Color3f(float(j), float(k), 1.0f);
            m.push_back(s);
        }
    return m;
}

} // namespace

TEST_CASE("reprojection re-bins moved hits with depth culling and fills holes from the nearest stratum", "[temporal][reprojection]") {
    const StrataLayout layout{4, 12, StrataKind::UniformSolidAngle};
    const Frame frame(Vector3f(0, 0, 1));
    std::vector<MovedStratum> m = pointsAtCentres(layout);
    // Nothing moves: every stratum gets its own point back.
    HemisphereStrata h = reprojectStrata(layout, m, Point3f::Zero(), frame, 1e-4f);
    for (size_t i = 0; i < m.size(); ++i) {
        CHECK((h.radiance[i] == m[i].radiance).all());
        CHECK(h.distance[i] == Approx(2.0f));
    }
    CHECK(stratumOf(layout, Vector3f(0, 0, 1)) == 0);
    // Depth culling: stratum 5's point pulled nearer along its direction wins over a farther one moved into it.
    const size_t target = 5, other = 6;
    m[target].next *= 0.5f;                           // distance 1, radiance (0, 5, 1)
    m[other].next = 3.0f * m[target].next.normalized(); // distance 3, into stratum 5 too
    for (bool swapOrder : {false, true}) {
        std::vector<MovedStratum> mm = m;
        if (swapOrder) std::swap(mm[target], mm[other]);
        h = reprojectStrata(layout, mm, Point3f::Zero(), frame, 1e-4f);
        CHECK((h.radiance[target] == Color3f(0, 5, 1)).all());
        CHECK(h.distance[target] == Approx(1.0f));
        // Stratum 6 lost its point: a hole, filled from the farthest of its nearest filled neighbours (distance 2, not stratum 5's 1).
        CHECK(h.distance[other] == Approx(2.0f));
        CHECK(h.radiance[other].z() == 1.0f);
    }
    // A point that moves below the tangent plane is dropped; a miss keeps its stratum (black at infinity) until a hit lands there.
    m = pointsAtCentres(layout);
    m[20].next = Point3f(0.3f, 0.2f, -1.0f);
    m[40].hit = false;
    m[40].radiance = Color3f::Zero();
    h = reprojectStrata(layout, m, Point3f::Zero(), frame, 1e-4f);
    CHECK(std::isinf(h.distance[40]));
    CHECK((h.radiance[40] == 0.0f).all());
    CHECK(h.distance[20] == Approx(2.0f)); // filled from a neighbour
    m[41].next = 1.5f * strataDirection(layout, 40 / layout.N, 40 % layout.N).cast<float>();
    h = reprojectStrata(layout, m, Point3f::Zero(), frame, 1e-4f);
    CHECK(h.distance[40] == Approx(1.5f));
}

namespace {

/// A diffuse ball moving over a diffuse floor, lit by a far point light (so its shading barely changes as it
/// moves): the floor's indirect light changes by the ball's motion alone, which reprojection can predict.
std::string movingBallScene() {
    return R"({"frames": 21, "camera": {"keys": [{"eye": [0, 3, 3], "target": [0, 0, 0]}]},
      "materials": {"d": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}},
      "objects": [
        {"name": "floor", "quad": {"origin": [-5, 0, 5], "edge_u": [10, 0, 0], "edge_v": [0, 0, -10]}, "material": "d"},
        {"name": "ball", "sphere": {"radius": 0.3}, "material": "d",
         "keys": [{"frame": 0, "translate": [-0.6, 0.6, 0]}, {"frame": 20, "translate": [0.6, 0.6, 0]}]}],
      "lights": [{"type": "point", "position": [40, 4, 6], "intensity": [8000, 8000, 8000]}]})";
}

IrradianceRecord floorRecord(const Accel &accel, int M, GatherTrace *trace) {
    const Emitters emitters(accel);
    GatherSettings g;
    g.hemisphere = M;
    g.pathTracing.bounces = 0;
    RayCounters rays;
    PCG32 rng(5, 9);
    return computeIrradianceRecord({accel, emitters, g}, RecordPlacement{Point3f(0, 0, 0), Normal3f(0, 1, 0), Normal3f(0, 1, 0), 1e-4f, 0}, rng, rays, trace);
}

} // namespace

TEST_CASE("the reprojection estimate of next frame's irradiance beats assuming no change, against a true resampling", "[temporal][reprojection]") {
    const Scene scene = parseScene(movingBallScene(), "ball.json");
    Accel accel(scene);
    double sumChange = 0, sumError = 0;
    for (int t = 3; t <= 13; t += 2) {
        accel.setFrame(float(t));
        GatherTrace trace;
        const IrradianceRecord now = floorRecord(accel, 48, &trace);
        const HemisphereStrata h = reprojectStrata(trace.strata.layout(), moveGather(scene, trace, t), now.p, Frame(now.n), 1e-4f);
        GatherSettings g;
        g.hemisphere = 48;
        const IrradianceRecord est = irradianceRecordFromStrata(h, Frame(now.n), RecordPlacement{now.p, now.n, now.n, 1e-4f, 0}, g, 10.0f);
        accel.setFrame(float(t + 1));
        const IrradianceRecord truth = floorRecord(accel, 96, nullptr);
        const double changeTrue = std::abs(double(truth.E.x() - now.E.x())), errEst = std::abs(double(est.E.x() - truth.E.x()));
        INFO("frame " << t << ": E(t) " << now.E.x() << ", E(t+1) " << truth.E.x() << ", estimate " << est.E.x());
        REQUIRE(changeTrue > 0.02 * double(now.E.x())); // the ball changes the light noticeably
        CHECK(errEst < 0.65 * changeTrue);               // measured 2-39% per frame
        sumChange += changeTrue;
        sumError += errEst;
    }
    INFO("total estimate error " << sumError << " against a total change of " << sumChange);
    CHECK(sumError < 0.25 * sumChange); // measured 13%
}

TEST_CASE("records on an animated object follow it exactly, and static ones stay put", "[temporal][objects]") {
    const Scene scene = loadScene(test::sourcePath("scenes/glossy-spheres.json"));
    const std::vector<test::SequenceFrame> seq = test::renderTemporal(scene, false, 0, 4, test::smallSettings(48, 48, 1, 1), TemporalMode::Lifespan);
    int followed = 0, stayed = 0;
    for (size_t t = 0; t + 1 < seq.size(); ++t)
        for (const RecordLife &a : seq[t].lives)
            for (const RecordLife &b : seq[t + 1].lives) {
                if (a.id != b.id || a.radiance != b.radiance) continue;
                const Point3f expect = a.moves ? objectStep(scene, a.object, int(t)).point(a.p) : a.p;
                CHECK((b.p - expect).norm() <= 1e-5f * (1.0f + expect.norm()));
                (a.moves ? followed : stayed) += 1;
            }
    CHECK(followed > 0);
    CHECK(stayed > 0);
}

TEST_CASE("interpolated pass 2 shades each frame with the radii in force at that frame: no more fallbacks than lifespan", "[temporal][fallbacks]") {
    // Both modes make the same records in pass 1; interpolated shades in pass 2, after neighbour clamping at later
    // frames has shrunk some of them. A frame must see the radii it had (docs/algorithms.md §1.6), so its coverage,
    // and the samples path traced for want of it, are those of lifespan's one pass.
    const Scene scene = loadScene(test::sourcePath("scenes/flythrough.json"));
    const RenderSettings rs = test::smallSettings(64, 64, 2, 3);
    const auto lifespan = test::renderTemporal(scene, true, 0, 9, rs, TemporalMode::Lifespan);
    const auto interpolated = test::renderTemporal(scene, true, 0, 9, rs, TemporalMode::Interpolated);
    REQUIRE(lifespan.size() == interpolated.size());
    auto fallbacks = [](const test::SequenceFrame &f) { return f.stats.cache.lookups.irradiance.fallbacks + f.stats.cache.lookups.radiance.fallbacks; };
    uint64_t total = 0;
    for (size_t f = 0; f < lifespan.size(); ++f) {
        INFO("frame " << f << ": fallbacks interpolated " << fallbacks(interpolated[f]) << ", lifespan " << fallbacks(lifespan[f]));
        CHECK(fallbacks(interpolated[f]) <= fallbacks(lifespan[f]));
        total += fallbacks(lifespan[f]);
    }
    CHECK(total > 0); // the comparison sees fallbacks at all
}

TEST_CASE("a sequence holds the records of the frames in flight, not every record it made", "[temporal][memory]") {
    // After pass 1 of frame t a sequence may hold only the records alive at some frame that is still to shade or
    // that frame t + 1's ends of lives read: one-pass modes, frames t - 1 and t; interpolated, whose pass 2 waits for
    // the successors of the lives in flight (at most delta_t_max frames), frames t - delta_t_max..t. Every record made
    // before would grow the sequence's memory with its length (the store kept them all before).
    const Scene scene = loadScene(test::sourcePath("scenes/sliding-sphere.json"));
    const RenderSettings rs = test::smallSettings(32, 32, 1, 1);
    struct Case {
        TemporalMode mode;
        int maxLifespan, window;
    };
    for (const Case k : {Case{TemporalMode::Lifespan, kNever, 1}, Case{TemporalMode::Extrapolated, kNever, 1}, Case{TemporalMode::Interpolated, 4, 4}}) {
        INFO(temporalModeNames().name(k.mode));
        TemporalSettings ts;
        ts.maxLifespan = k.maxLifespan;
        const auto frames = test::renderTemporal(scene, true, 0, 17, rs, k.mode, 2, ts);
        REQUIRE(frames.size() == 18);
        uint64_t made = 0;
        for (size_t t = 0; t < frames.size(); ++t) {
            made += frames[t].stats.created;
            // The records alive over the window, by kind and id (ids are per kind).
            std::set<std::pair<bool, uint32_t>> window;
            for (size_t f = size_t(std::max(0, int(t) - k.window)); f <= t; ++f)
                for (const RecordLife &l : frames[f].lives) window.insert({l.radiance, l.id});
            const uint64_t held = frames[t].stats.heldIrradiance.records + frames[t].stats.heldRadiance.records;
            INFO("frame " << t << ": held " << held << ", alive over the window " << window.size() << ", made so far " << made);
            CHECK(held <= window.size());
            CHECK(frames[t].stats.heldRadiance.bytes >= frames[t].stats.heldRadiance.records * sizeof(Persistent<RadianceRecord>));
        }
        CHECK(made > 2 * (frames.back().stats.heldIrradiance.records + frames.back().stats.heldRadiance.records)); // lives did end
    }
    // --max-lifespan auto bounds the window where it must (interpolated) and nowhere else; a number is kept.
    CHECK(maxLifespanFor(TemporalSettings{}, TemporalMode::Interpolated) == kInterpolatedLifespan);
    CHECK(maxLifespanFor(TemporalSettings{}, TemporalMode::Lifespan) == kNever);
    CHECK(maxLifespanFor(TemporalSettings{}, TemporalMode::Extrapolated) == kNever);
    TemporalSettings three;
    three.maxLifespan = 3;
    CHECK(maxLifespanFor(three, TemporalMode::Interpolated) == 3);
}

TEST_CASE("every temporal mode is bit-identical with 1 and 2 threads", "[temporal][determinism]") {
    const Scene scene = loadScene(test::sourcePath("scenes/glossy-spheres.json"));
    const RenderSettings rs = test::smallSettings(32, 32, 1, 2);
    for (TemporalMode mode : {TemporalMode::Lifespan, TemporalMode::Extrapolated, TemporalMode::Interpolated}) {
        INFO(temporalModeNames().name(mode));
        const auto one = test::renderTemporal(scene, true, 0, 3, rs, mode, 1), two = test::renderTemporal(scene, true, 0, 3, rs, mode, 2);
        REQUIRE(one.size() == two.size());
        size_t differing = 0;
        for (size_t f = 0; f < one.size(); ++f)
            for (size_t i = 0; i < one[f].image.pixels.size(); ++i) differing += (one[f].image.pixels[i] != two[f].image.pixels[i]).any() ? 1 : 0;
        CHECK(differing == 0);
        CHECK(one.back().stats.alive == two.back().stats.alive);
    }
}

TEST_CASE("auto mode: a camera-only animation gets records that never expire, new ones only where new surfaces show", "[temporal][auto]") {
    const Scene scene = loadScene(test::sourcePath("scenes/flythrough.json"));
    REQUIRE_FALSE(analyzeEffects(scene).lightingChanges());
    const TemporalPlan plan = planTemporal(TemporalMode::Auto, false, 6);
    CHECK(plan.neverExpire);
    CHECK(planTemporal(TemporalMode::Auto, true, 6).mode == TemporalMode::Interpolated);
    // One frame: nothing to reuse across frames, so nothing is kept for them (the frame's cache alone).
    CHECK(planTemporal(TemporalMode::Auto, true, 1).mode == TemporalMode::Off);
    CHECK(planTemporal(TemporalMode::Auto, false, 1).mode == TemporalMode::Off);
    CHECK(planTemporal(TemporalMode::Extrapolated, false, 6).mode == TemporalMode::Extrapolated);
    const auto seq = test::renderTemporal(scene, false, 0, 5, test::smallSettings(32, 32, 1, 1), TemporalMode::Auto);
    uint64_t later = 0;
    for (size_t f = 0; f < seq.size(); ++f) {
        CHECK(seq[f].stats.expired == 0);
        CHECK(seq[f].stats.neverExpire == seq[f].stats.alive);
        if (f > 0) later += seq[f].stats.created;
    }
    CHECK(later <= seq[0].stats.created);
}

TEST_CASE("extrapolation stress: temporal and spatial gradients never push a value negative, and a query on a record is finite", "[temporal][numerics]") {
    PCG32 rng(7, 3);
    const Eigen::AlignedBox3f bounds(Point3f::Constant(-2.0f), Point3f::Constant(2.0f));
    CacheSettings settings;
    for (WeightKind weight : {WeightKind::KappaMax, WeightKind::Ward}) {
        settings.weight = weight;
        // Irradiance: a record whose estimate falls to a tenth, extrapolated far past its life (s up to 40),
        // with gradients large enough to turn the value negative a tenth of a radius away.
        IrradianceCache irradiance(bounds, settings);
        IrradianceRecord r;
        r.n = Normal3f::UnitZ();
        r.radius = r.unclampedRadius = r.rMax = 0.5f;
        r.E = Color3f(1.0f, 0.5f, 0.25f);
        r.translationalGradient = Matrix3f::Constant(-40.0f);
        r.rotationalGradient = Matrix3f::Constant(25.0f);
        IrradianceRecord estimate = r;
        estimate.E *= 0.1f;
        for (float s : {0.0f, 1.0f, 5.0f, 40.0f}) {
            const IrradianceRecord x = blend(r, estimate, s);
            CHECK((x.E >= 0.0f).all());
            irradiance.insert(x, false);
        }
        const Interpolation on = irradiance.interpolate(r.p, r.n); // exactly on the records: d = 0
        CHECK(isFinite(on.E));
        CHECK(on.weightSum > 0.0f);
        CHECK(std::isfinite(on.weightSum));
        for (int i = 0; i < 2000; ++i) {
            const Point3f p(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, 0.0f);
            const Interpolation e = irradiance.interpolate(p, Normal3f(0.2f * (rng.nextFloat() - 0.5f), 0.0f, 1.0f).normalized());
            REQUIRE((isFinite(e.E) && (e.E >= 0.0f).all()));
        }
    }
    // Radiance: order-4 records whose own coefficients imply positive irradiance, with large per-coefficient
    // gradients and a temporal blend far past the estimate; in the record's frame the interpolated
    // coefficients never imply negative irradiance (the gradient term is dropped where it would).
    const int order = 4, n = order * order * 3;
    RadianceCache radiance(bounds, settings);
    for (float s : {0.0f, 3.0f, 20.0f}) {
        RadianceRecord a;
        a.frame = Frame(Normal3f::UnitZ());
        a.n = a.frame.n;
        a.order = order;
        a.radius = a.unclampedRadius = a.rMax = 0.5f;
        a.lambda.assign(size_t(n), 0.0f);
        a.gradS.resize(size_t(n));
        a.gradT.resize(size_t(n));
        for (int c = 0; c < 3; ++c) a.lambda[size_t(c)] = 1.0f; // l = 0: a constant positive radiance
        for (int i = 0; i < n; ++i) {
            a.gradS[size_t(i)] = 30.0f * (rng.nextFloat() - 0.5f);
            a.gradT[size_t(i)] = 30.0f * (rng.nextFloat() - 0.5f);
        }
        RadianceRecord est = a;
        for (float &v : est.lambda) v *= 0.5f; // dims, so the blend stays positive at l = 0
        const RadianceRecord x = blend(a, est, std::min(s, 1.5f));
        CHECK((impliedIrradiance(x.lambda.data(), order) > 0.0f).all());
        radiance.insert(x, false);
    }
    std::vector<float> local(static_cast<size_t>(n)), scratch(static_cast<size_t>(n));
    ShRotationCounters counters;
    for (int i = 0; i < 2000; ++i) {
        const Point3f p = i == 0 ? Point3f::Zero() : Point3f(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, 0.0f);
        const RadianceInterpolation ri = radiance.interpolate(p, Frame(Normal3f::UnitZ()), order, local.data(), scratch.data(), counters);
        REQUIRE(std::isfinite(ri.weightSum));
        bool finite = true;
        for (float v : local) finite = finite && std::isfinite(v);
        REQUIRE(finite);
        if (ri.records > 0) REQUIRE((impliedIrradiance(local.data(), order) >= -1e-5f).all());
    }
}
