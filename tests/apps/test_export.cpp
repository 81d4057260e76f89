// trc export: a scene's frame F written as a static trc JSON scene renders the same pt pixels as the
// scene at frame F, for the shipped glTF scene and a shipped JSON scene with motion; bad input writes nothing.
//
// Not bit for bit: the animated original is instanced (rays and hits go through the object transform), the
// export is static (world-space triangles in one BVH), so hit points and normals differ in the last float
// bits, and the scene bounds that scale ray offsets differ too. The pixels must agree to float rounding:
// every channel within 1e-4 relative (+1e-6 absolute) on all but 1% of the pixels, where a path could take
// another turn at a silhouette or a light sample's shadow ray, and the image means within 1e-4. (Measured
// 2026-12-20: no pixel beyond it; the largest relative differences 8.4e-6 (glTF) and 7.6e-6 (JSON).)
#include "core/image/image.h"
#include "tests/support/run_trc.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace trc;

namespace {

struct Agreement {
    size_t pixels = 0, differing = 0;
    double meanA = 0.0, meanB = 0.0, maxRel = 0.0;
};

Agreement agreement(const Image &a, const Image &b) {
    Agreement g;
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    g.pixels = a.pixels.size();
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        bool differs = false;
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixels[i][c], y = b.pixels[i][c];
            g.meanA += x;
            g.meanB += y;
            const double rel = std::abs(x - y) / (std::max(std::abs(x), std::abs(y)) + 1e-6);
            g.maxRel = std::max(g.maxRel, rel);
            differs = differs || std::abs(x - y) > 1e-4 * std::max(std::abs(x), std::abs(y)) + 1e-6;
        }
        g.differing += differs ? 1 : 0;
    }
    return g;
}

void checkRoundTrip(const std::string &scene, int frame) {
    test::TempDir dir;
    const std::string exported = dir.file("export"), a = dir.file("a"), b = dir.file("b");
    const std::string settings = " --mode pt --resolution 32x32 --spp 8 --noise static --seed 3 --quiet";
    const test::Run e = test::runTrc(dir, "export " + scene + " --frame " + std::to_string(frame) + " --out " + exported);
    INFO(scene << " frame " << frame << ": " << e.err);
    REQUIRE(e.status == 0);
    REQUIRE(std::filesystem::is_regular_file(exported + "/scene.json"));
    const test::Run r1 = test::runTrc(dir, "render " + scene + " --frames " + std::to_string(frame) + settings + " --out " + a);
    REQUIRE(r1.status == 0);
    const test::Run r2 = test::runTrc(dir, "render " + exported + "/scene.json --frames 0" + settings + " --out " + b);
    INFO(r2.err);
    REQUIRE(r2.status == 0);
    const Agreement g = agreement(readExr(test::frameExr(a, frame)), readExr(test::frameExr(b, 0)));
    INFO("differing pixels " << g.differing << " of " << g.pixels << ", max relative difference " << g.maxRel << ", means " << g.meanA << " " << g.meanB);
    CHECK(g.meanA > 0.0);
    CHECK(g.differing <= g.pixels / 100);
    CHECK(std::abs(g.meanA - g.meanB) <= 1e-4 * g.meanA);
}

} // namespace

TEST_CASE("trc export of the shipped glTF scene's frame 10 renders the same pt pixels", "[cli][export]") {
    checkRoundTrip(std::string(TRC_SOURCE_DIR) + "/scenes/gltf/glossy-slide.gltf", 10);
}

TEST_CASE("trc export of a JSON scene with motion (sliding-sphere frame 10) renders the same pt pixels", "[cli][export]") {
    checkRoundTrip(std::string(TRC_SOURCE_DIR) + "/scenes/sliding-sphere.json", 10);
}

TEST_CASE("trc export of a scene with moving spot lights (spot-light-box frame 6) renders the same pt pixels", "[cli][export]") {
    checkRoundTrip(std::string(TRC_SOURCE_DIR) + "/tests/scenes/spot-light-box.json", 6);
}

TEST_CASE("trc export refuses bad input with one line, exit status 2, and writes nothing", "[cli][export]") {
    test::TempDir dir;
    const std::string scene = std::string(TRC_SOURCE_DIR) + "/scenes/sliding-sphere.json", out = dir.file("out");
    for (const std::string &args : {"export " + scene + " --frame 30 --out " + out, "export " + scene + " --frame x --out " + out, "export " + scene,
                                    "export " + dir.file("missing.json") + " --out " + out, "export " + scene + " --out " + out + " --bogus 1"}) {
        const test::Run r = test::runTrc(dir, args);
        INFO(args << ": " << r.err);
        CHECK(r.status == 2);
        CHECK(test::lines(r.err) == 1);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}
