// RayTiming, the opt-in timer of the Embree queries Accel makes (core/render/ray_timing.h), and the
// frame profile `trc bench frame` prints from it (apps/bench/frame_profile.h): every query counted,
// and in every mode exactly the rays the frames report; nothing counted and the same pixels with the
// timer off; the timings nested as they must be (Embree within each phase and the frames, the phases
// within the frames, the frames within an outside stopwatch, no part negative).
#include "apps/bench/frame_profile.h"
#include "brdf/material_table.h"
#include "tests/support/cache_render.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"
#include "core/util/timer.h"

#include <catch2/catch.hpp>

#include <chrono>

using namespace trc;

namespace {

/// trc render's job for a shipped scene at 32x32, 4 spp, with the given mode, temporal mode and frames.
RenderJob smallJob(const Scene &scene, const std::string &mode, const std::string &temporal, const std::string &frames) {
    ParsedArgs args;
    args.positionals = {scene.path};
    args.values = {{"mode", mode}, {"temporal", temporal}, {"frames", frames}, {"resolution", "32x32"}, {"spp", "4"}, {"quiet", ""}};
    return resolveRenderJob(scene, args);
}

/// Checks the timings a profile must nest: no part of the breakdown negative; Embree's thread-seconds within the frames'
/// (and each phase's within the phase's, which the parts' signs check); the phases' wall-clock times within the frames',
/// and those within `stopwatch`, the caller's own clock around profileFrames.
void checkTimes(const FrameProfile &p, double stopwatch) {
    // A residual part ("the rest") is a difference of sums of doubles: where it is truly 0 it may come out a
    // few ulps of the frame's time below 0 (measured: -1.9e-17 s). Anything more negative is a real overlap.
    const double rounding = 1e-12 * p.threadSeconds();
    for (const TimePart &part : timeBreakdown(p)) {
        INFO(part.name << ": " << part.threadSeconds);
        CHECK(part.threadSeconds >= -rounding);
    }
    for (const TimePart &part : embreeByPhase(p)) {
        INFO("Embree " << part.name << ": " << part.threadSeconds);
        CHECK(part.threadSeconds >= -rounding);
    }
    CHECK(p.embree.seconds > 0.0);
    CHECK(p.embree.seconds <= p.threadSeconds());
    CHECK(p.recordsSeconds + p.estimateSeconds + p.shadingSeconds <= p.wallSeconds);
    CHECK(p.wallSeconds <= stopwatch);
}

} // namespace

TEST_CASE("with the timer on, a cache-mode frame's Embree calls are exactly the rays it reports", "[ray-timing]") {
    const Scene scene = loadScene(test::sourcePath("scenes/glossy-spheres.json"));
    const RenderSettings rs = test::smallSettings(32, 32, 4, 3);
    const int threads = 2;
    for (bool radiance : {false, true}) {
        INFO("radiance mode: " << radiance);
        RayTiming::enable(true);
        const RayTimes before = RayTiming::totals();
        const Timer t0;
        const FrameResult r = test::renderCacheMode(scene, radiance, 0, rs, CacheModeSettings(), threads);
        const double wall = t0.seconds();
        const RayTimes counted = RayTiming::totals() - before;
        RayTiming::enable(false);
        CHECK(counted.intersect == r.rays.camera + r.rays.indirect);
        CHECK(counted.occluded == r.rays.shadow);
        CHECK(counted.occluded > 0);
        CHECK(counted.seconds > 0.0);
        CHECK(counted.seconds <= wall * threads);
    }
}

TEST_CASE("with the timer off nothing is counted, and the pixels are bit-identical to a timed frame's", "[ray-timing]") {
    const Scene scene = loadScene(test::sourcePath("scenes/glossy-spheres.json"));
    const RenderSettings rs = test::smallSettings(32, 32, 4, 3);
    RayTiming::enable(false);
    const RayTimes before = RayTiming::totals();
    const FrameResult off = test::renderCacheMode(scene, true, 0, rs);
    const RayTimes counted = RayTiming::totals() - before;
    CHECK(counted.intersect == 0);
    CHECK(counted.occluded == 0);
    CHECK(counted.seconds == 0.0);
    RayTiming::enable(true);
    const FrameResult on = test::renderCacheMode(scene, true, 0, rs);
    RayTiming::enable(false);
    REQUIRE(on.image.pixels.size() == off.image.pixels.size());
    size_t differing = 0;
    for (size_t i = 0; i < on.image.pixels.size(); ++i) differing += (on.image.pixels[i] != off.image.pixels[i]).any() ? 1 : 0;
    CHECK(differing == 0);
}

TEST_CASE("frame profiles in every mode: Embree's calls are the frames' rays, and the timings nest", "[ray-timing]") {
    const RenderThreads threads(2);
    // A moving light: the temporal modes estimate with re-shading (shadow rays) and replace records (visibility rays).
    const Scene scene = loadScene(test::sourcePath("scenes/moving-light.json"));
    Accel accel(scene);
    for (const char *mode : {"diffuse", "radiance"})
        for (const char *temporal : {"off", "lifespan", "extrapolated", "interpolated"}) {
            INFO(mode << " mode, temporal " << temporal);
            const Timer stopwatch;
            const FrameProfile p = profileFrames(accel, smallJob(scene, mode, temporal, "0:2"), threads.count());
            const double seconds = stopwatch.seconds();
            CHECK(p.frames == 3);
            CHECK(p.embree.intersect == p.rays.camera + p.rays.indirect);
            CHECK(p.embree.occluded == p.rays.shadow);
            CHECK((p.shProjectionSeconds > 0.0) == (std::string(mode) == "radiance"));
            // Records on static geometry are followed: no estimate, updates at the ends of lives instead.
            CHECK((p.estimateEmbreeSeconds + p.followEmbreeSeconds > 0.0) == (std::string(temporal) != "off"));
            checkTimes(p, seconds);
        }
}
