// The hard-scene suite (scenes/hard/): every frame of every scene renders in
// pt, diffuse and radiance mode, and the animated ones in every temporal mode,
// with finite, non-negative pixels, no invalid (NaN or Inf) sample, no record
// rejected for a non-finite value (every test checks both) and sane statistics; the
// black scene is exactly black; no light leaks through the thin gap; a light
// that enters late and a sudden motion after a static stretch show within
// delta_t_max frames; the same scene at 1e-3 and 1e4 units gives the same image.
#include "tests/support/cache_render.h"
#include "brdf/material_table.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <limits>

using namespace trc;

namespace {

enum class Mode { Pt, Diffuse, Radiance };
const char *name(Mode m) { return m == Mode::Pt ? "pt" : m == Mode::Diffuse ? "diffuse" : "radiance"; }

/// Every test of the suite renders through these: each frame it renders must have no NaN or Inf sample and
/// no record rejected for a non-finite value (pt makes no records).
void checkCaught(uint64_t invalidSamples, const CacheFrameStats &stats) {
    CHECK(invalidSamples == 0);
    CHECK(stats.rejectedRecords == 0);
}

FrameResult renderMode(const Scene &scene, Mode mode, int frame, int size, int spp) {
    const RenderSettings rs = test::smallSettings(size, size, spp, 3);
    CacheFrameStats stats;
    FrameResult fr;
    if (mode == Mode::Pt) {
        RenderThreads threads(2);
        Accel accel(scene);
        fr = renderFrame(accel, frame, rs, nullptr);
    } else {
        fr = test::renderCacheMode(scene, mode == Mode::Radiance, frame, rs, {}, 2, nullptr, &stats);
    }
    checkCaught(fr.invalidSamples, stats);
    return fr;
}

double meanLuminance(const Image &im) {
    double sum = 0.0;
    for (const Color3f &c : im.pixels) sum += luminance(c);
    return sum / double(im.pixels.size());
}

bool finiteNonNegative(const Image &im) {
    bool ok = true;
    for (const Color3f &c : im.pixels) ok = ok && isFinite(c) && (c >= 0.0f).all();
    return ok;
}

std::vector<Scene> hardScenes() {
    std::vector<Scene> scenes;
    for (const auto &e : std::filesystem::directory_iterator(test::sourcePath("scenes/hard")))
        if (e.path().extension() == ".json") scenes.push_back(loadScene(e.path().string()));
    return scenes;
}

constexpr TemporalMode kTemporalModes[] = {TemporalMode::Lifespan, TemporalMode::Extrapolated, TemporalMode::Interpolated};

/// Temporal settings with delta_t_max = maxLifespan (kNever: none; the default is kAutoLifespan) and change detection on or off.
TemporalSettings temporalSettings(int maxLifespan, bool detectChanges = true) {
    TemporalSettings ts;
    ts.maxLifespan = maxLifespan;
    ts.detectChanges = detectChanges;
    return ts;
}

/// A sequence in a cache mode with record reuse by `mode`, by default with trc's temporal defaults; every frame's
/// non-finite samples and records are caught.
std::vector<test::SequenceFrame> sequence(const Scene &scene, bool radiance, TemporalMode mode, int size, int spp, const TemporalSettings &ts = {}) {
    std::vector<test::SequenceFrame> frames = test::renderTemporal(scene, radiance, 0, scene.frames - 1, test::smallSettings(size, size, spp, 3), mode, 2, ts);
    for (const test::SequenceFrame &f : frames) checkCaught(f.invalidSamples, f.stats.cache);
    return frames;
}

/// Every frame of a scene with per-frame caching (--temporal off).
std::vector<Image> perFrame(const Scene &scene, bool radiance, const RenderSettings &rs) {
    std::vector<Image> out;
    for (int f = 0; f < scene.frames; ++f) {
        CacheFrameStats stats;
        const FrameResult fr = test::renderCacheMode(scene, radiance, f, rs, {}, 2, nullptr, &stats);
        checkCaught(fr.invalidSamples, stats);
        out.push_back(fr.image);
    }
    return out;
}

} // namespace

TEST_CASE("hard scenes: finite, non-negative pixels, no invalid sample and no rejected record in pt, diffuse and radiance mode on every frame", "[hard]") {
    const std::vector<Scene> scenes = hardScenes();
    CHECK(scenes.size() >= 8);
    for (const Scene &scene : scenes)
        for (int frame = 0; frame < scene.frames; ++frame)
            for (Mode mode : {Mode::Pt, Mode::Diffuse, Mode::Radiance}) {
                INFO(scene.name << " frame " << frame << " " << name(mode));
                const FrameResult fr = renderMode(scene, mode, frame, 20, 2);
                CHECK(finiteNonNegative(fr.image));
            }
}

TEST_CASE("hard scenes: the animated ones in every temporal mode give finite pixels, no invalid sample, no rejected record and lifespans within [1, delta_t_max]", "[hard][temporal]") {
    size_t animated = 0;
    for (const Scene &scene : hardScenes()) {
        if (scene.frames == 1) continue;
        ++animated;
        for (bool radiance : {false, true})
            for (TemporalMode mode : kTemporalModes) {
                INFO(scene.name << (radiance ? " radiance " : " diffuse ") << temporalModeNames().name(mode));
                const std::vector<test::SequenceFrame> frames = sequence(scene, radiance, mode, 20, 1, temporalSettings(6));
                REQUIRE(frames.size() == size_t(scene.frames));
                for (size_t f = 0; f < frames.size(); ++f) {
                    INFO("frame " << f);
                    CHECK(finiteNonNegative(frames[f].image));
                    CHECK(std::isfinite(frames[f].stats.secondsEstimate));
                    CHECK(frames[f].stats.neverExpire == 0);
                    for (const RecordLife &r : frames[f].lives) CHECK((r.lifespan >= 1 && r.lifespan <= 6));
                }
            }
    }
    CHECK(animated >= 3);
}

TEST_CASE("hard scenes: a NaN or Inf light: every record gathered is rejected and counted, none inserted, and the samples are counted invalid", "[hard][nan]") {
    // Inside a closed box every wall point sees the light, so every gather is NaN or Inf and is rejected; nothing is
    // ever inserted, so no pixel is ever covered and each of the 16 x 16 pixels is gathered exactly once over the
    // placement passes (docs/algorithms.md §6.3). The image stays finite.
    constexpr int kSize = 16, kPixels = kSize * kSize;
    const RenderSettings rs = test::smallSettings(kSize, kSize, 2, 3);
    const std::string box = R"({"camera": {"keys": [{"eye": [0, 0, 0.5], "target": [0, 0, -1]}]},
      "materials": {"d": {"type": "diffuse", "albedo": [0.7, 0.7, 0.7]}},
      "objects": [
        {"name": "floor", "quad": {"origin": [-1, -1, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2]}, "material": "d"},
        {"name": "ceiling", "quad": {"origin": [-1, 1, -1], "edge_u": [0, 0, 2], "edge_v": [2, 0, 0]}, "material": "d"},
        {"name": "back", "quad": {"origin": [-1, -1, -1], "edge_u": [0, 2, 0], "edge_v": [2, 0, 0]}, "material": "d"},
        {"name": "front", "quad": {"origin": [-1, -1, 1], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0]}, "material": "d"},
        {"name": "left", "quad": {"origin": [-1, -1, -1], "edge_u": [0, 0, 2], "edge_v": [0, 2, 0]}, "material": "d"},
        {"name": "right", "quad": {"origin": [1, -1, -1], "edge_u": [0, 2, 0], "edge_v": [0, 0, 2]}, "material": "d"}],
      "lights": [{"type": "point", "position": [0.3, 0.5, 0], "intensity": [1, 1, 1]}]})";
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        Scene scene = parseScene(box, "box.json");
        scene.lights[0].intensity = Color3f::Constant(bad);
        for (bool radiance : {false, true}) {
            INFO("light intensity " << bad << (radiance ? ", radiance mode" : ", diffuse mode"));
            CacheFrameStats stats;
            const FrameResult fr = test::renderCacheMode(scene, radiance, 0, rs, {}, 2, nullptr, &stats);
            CHECK(stats.rejectedRecords == uint64_t(kPixels));
            CHECK(stats.recordsCreated + stats.radianceRecordsCreated == 0);
            CHECK(fr.invalidSamples > 0);
            CHECK(finiteNonNegative(fr.image));
        }
        for (TemporalMode mode : kTemporalModes)
            for (const test::SequenceFrame &f : test::renderTemporal(scene, false, 0, 1, rs, mode)) {
                INFO("light intensity " << bad << ", " << temporalModeNames().name(mode));
                CHECK(f.stats.cache.rejectedRecords == uint64_t(kPixels));
                CHECK(f.stats.alive == 0);
                CHECK(f.invalidSamples > 0);
            }
    }
}

TEST_CASE("hard scenes: a scene without emission is exactly black", "[hard]") {
    const Scene scene = loadScene(test::sourcePath("scenes/hard/black.json"));
    for (Mode mode : {Mode::Pt, Mode::Diffuse, Mode::Radiance}) {
        const FrameResult fr = renderMode(scene, mode, 0, 16, 2);
        for (const Color3f &c : fr.image.pixels) REQUIRE((c == 0.0f).all());
    }
}

TEST_CASE("hard scenes: no light leaks through the gap under the wall", "[hard]") {
    // The camera sees the dark side of a wall whose only opening is a 5 mm gap at the
    // floor; the cache must not be brighter there than the path-traced image.
    const Scene scene = loadScene(test::sourcePath("scenes/hard/thin-gap.json"));
    const double pt = meanLuminance(renderMode(scene, Mode::Pt, 0, 32, 256).image);
    const double lit = meanLuminance(renderMode(loadScene(test::sourcePath("scenes/hard/corners-thin.json")), Mode::Pt, 0, 32, 16).image);
    CHECK(pt < 0.05 * lit);
    for (Mode mode : {Mode::Diffuse, Mode::Radiance}) {
        const double cached = meanLuminance(renderMode(scene, mode, 0, 32, 16).image);
        INFO("dark side: pt " << pt << ", " << name(mode) << " mode " << cached << "; the same room lit directly: " << lit);
        CHECK(cached <= 1.5 * pt + 1e-3 * lit);
    }
}

TEST_CASE("hard scenes: a light that enters at frame 11 shows at once in every temporal mode, with no delta_t_max", "[hard][temporal]") {
    // scenes/hard/late-light.json: the lamp is far outside the room until frame 10 and in it from frame 11.
    const Scene scene = loadScene(test::sourcePath("scenes/hard/late-light.json"));
    constexpr int kEnters = 11;
    const RenderSettings rs = test::smallSettings(24, 24, 2, 3);
    for (bool radiance : {false, true}) {
        const std::vector<Image> off = perFrame(scene, radiance, rs);
        for (TemporalMode mode : kTemporalModes)
            for (bool detect : {true, false}) {
                // Blind to the change, one mode shows it as well as three (their records live on alike).
                if (!detect && mode != TemporalMode::Interpolated) continue;
                const std::vector<test::SequenceFrame> frames = sequence(scene, radiance, mode, 24, 2, temporalSettings(kNever, detect));
                int wrong = 0; // frames from kEnters on more than 5% off per-frame caching's mean
                for (int f = 0; f < scene.frames; ++f) {
                    const double m = meanLuminance(frames[size_t(f)].image), ref = meanLuminance(off[size_t(f)]);
                    INFO((radiance ? "radiance " : "diffuse ") << temporalModeNames().name(mode) << (detect ? "" : " without change detection") << " frame " << f
                                                               << ": mean " << m << ", per-frame caching " << ref);
                    if (f < kEnters) CHECK(m == 0.0);
                    else REQUIRE(ref > 0.0);
                    if (f >= kEnters && std::abs(m - ref) > 0.05 * ref) ++wrong;
                    if (detect) CHECK(!(f >= kEnters && std::abs(m - ref) > 0.05 * ref));
                }
                INFO((radiance ? "radiance " : "diffuse ") << temporalModeNames().name(mode) << ": " << wrong << " frames more than 5% off, change detection "
                                                           << (detect ? "on" : "off"));
                // Without change detection and delta_t_max the records of the dark room live on: the light is missing.
                if (!detect) CHECK(wrong > 0);
            }
    }
}

TEST_CASE("hard scenes: after 20 static frames a sudden motion ghosts for at most one frame with no delta_t_max", "[hard][temporal][ghosting]") {
    // scenes/ghosting.json: the ball rests until frame 20 and rolls until frame 30.
    const Scene scene = loadScene(test::sourcePath("scenes/ghosting.json"));
    constexpr int kStarts = 20, kStops = 30;
    const RenderSettings rs = test::smallSettings(32, 32, 2, 2);
    const std::vector<Image> off = perFrame(scene, false, rs);
    // Where the motion changes per-frame caching's image by more than 10%: where a ghost would show.
    std::vector<size_t> moved;
    for (size_t i = 0; i < off[0].pixels.size(); ++i) {
        const double before = luminance(off[19].pixels[i]), after = luminance(off[size_t(scene.frames - 1)].pixels[i]);
        if (std::abs(after - before) > 0.1 * std::max(before, after)) moved.push_back(i);
    }
    REQUIRE(moved.size() >= 20);
    // A frame's relMSE against per-frame caching's on the pixels the motion changes.
    auto relMse = [&](const std::vector<test::SequenceFrame> &frames, int f) {
        double rel = 0.0;
        for (size_t i : moved) {
            const double x = luminance(frames[size_t(f)].image.pixels[i]), y = luminance(off[size_t(f)].pixels[i]);
            rel += (x - y) * (x - y) / (y * y + 0.01);
        }
        return rel / double(moved.size());
    };
    // The frames after `from` until the error stays within 1.5x that of the static frames 5..19.
    auto ghostFrames = [&](const std::vector<test::SequenceFrame> &frames, int from, int to) {
        double still = 0.0;
        for (int f = 5; f < kStarts; ++f) still = std::max(still, relMse(frames, f));
        int last = from - 1;
        for (int f = from; f < to; ++f)
            if (relMse(frames, f) > 1.5 * still) last = f;
        return last - (from - 1);
    };
    for (TemporalMode mode : kTemporalModes) {
        const std::vector<test::SequenceFrame> detected = sequence(scene, false, mode, 32, 2);
        // The motion's start shows at once: its first three frames are within 1.5x the static error. Later frames of the
        // steady motion carry the a^t error of the lives tau gives in the lifespan and extrapolated modes; interpolated's
        // stay within it throughout.
        const int afterStop = ghostFrames(detected, kStops, scene.frames),
                  afterStart = ghostFrames(detected, kStarts, mode == TemporalMode::Interpolated ? kStops : kStarts + 3);
        INFO(temporalModeNames().name(mode) << " on the " << moved.size() << " pixels the motion changes: ghosted for " << afterStart
                                            << " frames after the motion starts (of " << (mode == TemporalMode::Interpolated ? kStops - kStarts : 3) << ") and "
                                            << afterStop << " after it stops with no delta_t_max");
        CHECK(afterStart <= 1);
        CHECK(afterStop <= 1);
    }
    // Blind to the motion (no change detection, delta_t_max 40) the ghost lasts; shown in interpolated mode (the other
    // modes' records live on alike).
    const int blind = ghostFrames(sequence(scene, false, TemporalMode::Interpolated, 32, 2, temporalSettings(40, false)), kStops, scene.frames);
    INFO("interpolated with delta_t_max 40 and no change detection: ghosted for " << blind << " frames after the motion stops");
    CHECK(blind > 5);
}

TEST_CASE("hard scenes: the same scene at 1e-3 and 1e4 units gives the same image in every mode", "[hard][scale]") {
    const std::string path = test::sourcePath("scenes/cornell-box.json"), meshes = test::sourcePath("scenes/");
    const Scene unit = test::scaledScene(path, meshes, 1.0f);
    for (Mode mode : {Mode::Pt, Mode::Diffuse, Mode::Radiance}) {
        const Image ref = renderMode(unit, mode, 0, 32, 2).image;
        for (float s : {1e-3f, 1e4f}) {
            const double rel = test::relMse(renderMode(test::scaledScene(path, meshes, s), mode, 0, 32, 2).image, ref);
            INFO(name(mode) << " at scale " << s << ": relMSE " << rel << " against unit scale");
            CHECK(rel <= 1e-3);
        }
    }
}

TEST_CASE("hard scenes: an object moving through records' positions leaves no stale light behind", "[hard][temporal]") {
    // scenes/hard/pass-through.json: a cube sinks through the floor where records sit, then rises elsewhere.
    const Scene scene = loadScene(test::sourcePath("scenes/hard/pass-through.json"));
    const RenderSettings rs = test::smallSettings(24, 24, 2, 3);
    for (bool radiance : {false, true}) {
        const std::vector<Image> off = perFrame(scene, radiance, rs);
        for (TemporalMode mode : kTemporalModes) {
            const std::vector<test::SequenceFrame> frames = sequence(scene, radiance, mode, 24, 2);
            for (int f = 0; f < scene.frames; ++f) {
                const double m = meanLuminance(frames[size_t(f)].image), ref = meanLuminance(off[size_t(f)]);
                INFO((radiance ? "radiance " : "diffuse ") << temporalModeNames().name(mode) << " frame " << f << ": mean " << m << ", per-frame caching " << ref);
                CHECK(std::abs(m - ref) <= 0.1 * ref);
            }
        }
    }
}
