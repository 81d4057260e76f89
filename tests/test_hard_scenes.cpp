// The hard-scene suite (scenes/hard/): every frame of every scene renders in
// pt and diffuse mode with finite, non-negative pixels and no invalid sample;
// the black scene is exactly black; no light leaks through the thin gap.
#include "cache_render.h"
#include "render_util.h"
#include "test_util.h"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace trc;

namespace {

FrameResult renderMode(const Scene &scene, bool diffuse, int frame, int size, int spp) {
    const RenderSettings rs = test::smallSettings(size, size, spp, 3);
    if (!diffuse) {
        RenderThreads threads(2);
        Accel accel(scene);
        return renderFrame(accel, frame, rs, nullptr);
    }
    return test::renderCacheMode(scene, false, frame, rs);
}

double meanLuminance(const Image &im) {
    double sum = 0.0;
    for (const Color3f &c : im.pixels) sum += luminance(c);
    return sum / double(im.pixels.size());
}

} // namespace

TEST_CASE("hard scenes: finite, non-negative pixels in pt and diffuse mode on every frame", "[hard]") {
    size_t scenes = 0;
    for (const auto &e : std::filesystem::directory_iterator(test::sourcePath("scenes/hard"))) {
        if (e.path().extension() != ".json") continue;
        ++scenes;
        const Scene scene = loadScene(e.path().string());
        for (int frame = 0; frame < scene.frames; ++frame)
            for (bool diffuse : {false, true}) {
                INFO(e.path().filename().string() << " frame " << frame << (diffuse ? " diffuse" : " pt"));
                const FrameResult fr = renderMode(scene, diffuse, frame, 20, 2);
                CHECK(fr.invalidSamples == 0);
                bool ok = true;
                for (const Color3f &c : fr.image.pixels) ok = ok && isFinite(c) && (c >= 0.0f).all();
                CHECK(ok);
            }
    }
    CHECK(scenes >= 6);
}

TEST_CASE("hard scenes: a scene without emission is exactly black", "[hard]") {
    const Scene scene = loadScene(test::sourcePath("scenes/hard/black.json"));
    for (bool diffuse : {false, true}) {
        const FrameResult fr = renderMode(scene, diffuse, 0, 16, 2);
        for (const Color3f &c : fr.image.pixels) REQUIRE((c == 0.0f).all());
    }
}

TEST_CASE("hard scenes: no light leaks through the gap under the wall", "[hard]") {
    // The camera sees the dark side of a wall whose only opening is a 5 mm gap at the
    // floor; the cache must not be brighter there than the path-traced image.
    const Scene scene = loadScene(test::sourcePath("scenes/hard/thin-gap.json"));
    const double pt = meanLuminance(renderMode(scene, false, 0, 32, 256).image);
    const double cached = meanLuminance(renderMode(scene, true, 0, 32, 16).image);
    const double lit = meanLuminance(renderMode(loadScene(test::sourcePath("scenes/hard/corners-thin.json")), false, 0, 32, 16).image);
    INFO("dark side: pt " << pt << ", diffuse mode " << cached << "; the same room lit directly: " << lit);
    CHECK(cached <= 1.5 * pt + 1e-3 * lit);
    CHECK(pt < 0.05 * lit);
}
