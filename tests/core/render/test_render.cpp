#include "tests/support/render_util.h"
#include "brdf/material_table.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

static Image render(const Scene &scene, int threads, uint64_t seed = 0, int spp = 4, int bounces = 2) {
    return test::renderPt(scene, test::smallSettings(40, 30, spp, bounces, seed), threads);
}

TEST_CASE("identical pixels with 1 and 2 threads and across runs", "[render]") {
    const Scene scene = loadScene(test::sourcePath("scenes/cornell-box.json"));
    const Image a = render(scene, 1), b = render(scene, 2), c = render(scene, 2);
    REQUIRE(a.pixels.size() == b.pixels.size());
    size_t differing = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) differing += !(a.pixels[i] == b.pixels[i]).all() || !(b.pixels[i] == c.pixels[i]).all();
    CHECK(differing == 0);
    // A different seed gives different noise.
    const Image d = render(scene, 2, 99);
    differing = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) differing += !(a.pixels[i] == d.pixels[i]).all();
    CHECK(differing > a.pixels.size() / 2);
}

TEST_CASE("pt is scale-invariant: the Cornell box at 1e-3 and 1e4 units", "[render][scale]") {
    const std::string path = test::sourcePath("scenes/cornell-box.json"), meshes = test::sourcePath("scenes/");
    const RenderSettings rs = test::smallSettings(32, 32, 4, 2);
    const Image unit = test::renderPt(test::scaledScene(path, meshes, 1.0f), rs);
    for (float s : {1e-3f, 1e4f}) {
        const double rel = test::relMse(test::renderPt(test::scaledScene(path, meshes, s), rs), unit);
        INFO("scale " << s << ": relMSE " << rel);
        CHECK(rel <= 1e-3);
    }
}

TEST_CASE("a pixel of 4096 samples of a constant radiance is that radiance to 1e-6", "[render][accumulation]") {
    // An emitter filling the view: every camera sample is its radiance exactly (emitters reflect nothing), so each pixel
    // is the mean of 4096 equal samples. A float running sum drops the low bits of every addend once it has grown
    // (4096 x 0.1f in float sums to 409.6158, a mean 3.9e-5 too high).
    const Scene scene = parseScene(R"({
      "camera": {"resolution": [4, 4], "fov": 20, "keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
      "materials": {"e": {"type": "emitter", "radiance": [0.1, 0.7, 0.123]}},
      "objects": [{"name": "panel", "quad": {"origin": [-5, -5, 0], "edge_u": [10, 0, 0], "edge_v": [0, 10, 0]}, "material": "e"}]})",
                                   "panel.json");
    const Color3f L(0.1f, 0.7f, 0.123f);
    for (int bounces : {0, 2}) {
        const Image im = test::renderPt(scene, test::smallSettings(4, 4, 4096, bounces));
        double worst = 0;
        for (const Color3f &c : im.pixels)
            for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(double(c[k]) - double(L[k])) / double(L[k]));
        INFO(bounces << " bounces: largest relative error of a pixel " << worst);
        CHECK(worst <= 1e-6);
    }
}

TEST_CASE("the strata grid uses exactly spp strata", "[render]") {
    for (int n : {1, 2, 4, 7, 12, 16, 64}) {
        int sx, sy;
        strataGrid(n, sx, sy);
        CHECK(sx * sy == n);
        CHECK(sx <= sy);
    }
}

// A diffuse plane y = 0 lit by a point light at height h: the radiance toward
// the camera is albedo/pi * I cos(theta) / r^2, exactly (no indirect light).
TEST_CASE("direct light from a point light matches the analytic value", "[render]") {
    const Scene scene = parseScene(R"({
      "camera": {"resolution": [9, 9], "fov": 10, "keys": [{"eye": [0.3, 5, 0.2], "target": [0.3, 0, 0.2], "up": [0, 0, -1]}]},
      "materials": {"d": {"type": "diffuse", "albedo": [0.5, 0.25, 0.8]}},
      "objects": [{"name": "floor", "quad": {"origin": [-10, 0, 10], "edge_u": [20, 0, 0], "edge_v": [0, 0, -20]}, "material": "d"}],
      "lights": [{"type": "point", "position": [0, 2, 0], "intensity": [3, 3, 3]}]})",
                                   "point.json");
    const Image im = test::renderPt(scene, test::smallSettings(9, 9, 1, 0));
    // The centre pixel looks straight down at (0.3, 0, 0.2).
    const Vector3f x(0.3f, 0.0f, 0.2f), toLight = Vector3f(0, 2, 0) - x;
    const float r2 = toLight.squaredNorm(), cosT = toLight.normalized().y();
    const float expected = 0.5f / kPi * 3.0f * cosT / r2;
    // The centre pixel's footprint is ~0.1 wide at 5 units: the radiance varies by < 2% over it.
    CHECK(im.at(4, 4).x() == Approx(expected).epsilon(0.02));
    CHECK(im.at(4, 4).y() / im.at(4, 4).x() == Approx(0.5f).epsilon(1e-4));
}

TEST_CASE("emitters show their radiance from the front only", "[render]") {
    const std::string base = R"({
      "camera": {"resolution": [4, 4], "fov": 20, "keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
      "materials": {"e": {"type": "emitter", "radiance": [2, 3, 4]}},
      "objects": [{"name": "panel", "quad": {"origin": [-1, -1, 0], "edge_u": EU, "edge_v": EV}, "material": "e"}]})";
    auto sceneFacing = [&](const char *eu, const char *ev) {
        std::string s = base;
        s.replace(s.find("EU"), 2, eu);
        s.replace(s.find("EV"), 2, ev);
        return parseScene(s, "panel.json");
    };
    const Image front = render(sceneFacing("[2, 0, 0]", "[0, 2, 0]"), 2, 0, 1, 0);
    const Image back = render(sceneFacing("[0, 2, 0]", "[2, 0, 0]"), 2, 0, 1, 0);
    CHECK((front.at(20, 15) == Color3f(2, 3, 4)).all());
    CHECK((back.at(20, 15) == 0.0f).all());
}

TEST_CASE("pt in waves of packets agrees with pt one path at a time on every shipped scene", "[render][packets]") {
    // The same samples, drawn in the same order from each sample's generator, and the same hits (Embree's packet and
    // single-ray kernels may round a placed instance differently): every pixel agrees to float rounding. Frame 7 has
    // every animated object between keys; 12 spp at 3 bounces reaches Russian roulette (rrDepth 2 here).
    std::vector<std::string> files;
    for (const char *s : {"cornell-box", "diffuse-room", "flythrough", "ghosting", "glossy-spheres", "moving-light", "sliding-sphere"})
        files.push_back(test::sourcePath(std::string("scenes/") + s + ".json"));
    for (const char *s : {"glossy-slide", "textured-slide", "textured-orbit"}) files.push_back(test::sourcePath(std::string("scenes/gltf/") + s + ".gltf"));
    for (const std::string &file : files) {
        INFO(file);
        const Scene scene = loadScene(file);
        Accel accel(scene);
        RenderSettings rs = test::smallSettings(24, 20, 12, 3, 5);
        rs.pt.rrDepth = 2;
        const FrameResult waves = renderFrame(accel, 7, rs, nullptr);
        rs.pt.batching = PathBatching::Single;
        const FrameResult single = renderFrame(accel, 7, rs, nullptr);
        CHECK(waves.rays.camera == single.rays.camera);
        CHECK(waves.rays.shadow == single.rays.shadow);
        CHECK(waves.rays.indirect == single.rays.indirect);
        size_t identical = 0, aovsDiffer = 0;
        double worst = 0.0, sum = 0.0;
        for (size_t i = 0; i < waves.image.pixels.size(); ++i) {
            const Color3f a = waves.image.pixels[i], b = single.image.pixels[i];
            identical += (a == b).all();
            aovsDiffer += !(waves.albedo.pixels[i] == single.albedo.pixels[i]).all() || !(waves.material.pixels[i] == single.material.pixels[i]).all();
            sum += double(luminance(b));
            worst = std::max(worst, double((a - b).abs().maxCoeff() / (b.abs().maxCoeff() + 1e-3f)));
        }
        CHECK(sum > 0.0); // the frame is lit
        CHECK(worst <= 1e-5); // measured: at most 2.1e-6 (moving-light), most scenes bit-identical
        CHECK(aovsDiffer == 0);
        INFO(identical << " of " << waves.image.pixels.size() << " pixels identical");
    }
}
