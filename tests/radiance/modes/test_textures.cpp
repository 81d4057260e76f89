// Textured albedo in the cache modes (docs/algorithms.md §7.8): the irradiance records hold irradiance, and each
// shaded point multiplies it by its own texel's albedo, so a two-colour floor shows both colours as path tracing does.
#include "tests/support/cache_render.h"
#include "tests/support/png_util.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

namespace {

/// A closed white box (y up) whose floor is textured: red-ish on its left half (x < 0), blue-ish on its right.
std::string texturedBox(const test::TempDir &dir) {
    test::writeFile(dir.file("floor.png"), test::pngBytes(2, 1, 3, {220, 40, 10, 10, 50, 210}));
    auto quad = [](const std::string &name, const char *mat, std::vector<float> o, std::vector<float> u, std::vector<float> v) {
        return nlohmann::json{{"name", name}, {"material", mat}, {"quad", {{"origin", o}, {"edge_u", u}, {"edge_v", v}}}};
    };
    nlohmann::json j = {
        {"camera", {{"resolution", {32, 32}}, {"fov", 50}, {"keys", {{{"frame", 0}, {"eye", {0, 1.2, 2.2}}, {"target", {0, 0, 0}}, {"up", {0, 1, 0}}}}}}},
        {"materials",
         {{"white", {{"type", "diffuse"}, {"albedo", {0.8, 0.8, 0.8}}}},
          {"floor", {{"type", "diffuse"}, {"albedo", {{"texture", "floor.png"}, {"filter", "nearest"}, {"wrap", "clamp"}}}}}}},
        {"objects",
         {quad("floor", "floor", {-1, 0, 1}, {2, 0, 0}, {0, 0, -2}), quad("ceiling", "white", {-1, 2, -1}, {2, 0, 0}, {0, 0, 2}),
          quad("back", "white", {-1, 0, -1}, {2, 0, 0}, {0, 2, 0}), quad("left", "white", {-1, 0, 1}, {0, 0, -2}, {0, 2, 0}),
          quad("right", "white", {1, 0, -1}, {0, 0, 2}, {0, 2, 0})}},
        {"lights", {{{"type", "point"}, {"position", {0, 1.8, 0}}, {"intensity", {2, 2, 2}}}}}};
    return test::writeFile(dir.file("box.json"), j.dump());
}

/// Mean colour of the image's columns [x0, x1) over its lower half (the floor).
Color3f floorMean(const Image &im, int x0, int x1) {
    Color3f sum = Color3f::Zero();
    int n = 0;
    for (int y = im.height * 3 / 4; y < im.height; ++y)
        for (int x = x0; x < x1; ++x, ++n) sum += im.at(x, y);
    return sum / float(n);
}

} // namespace

TEST_CASE("a textured floor in the cache modes matches path tracing on each colour, channel by channel", "[texture][cache]") {
    test::TempDir dir;
    const Scene scene = loadScene(texturedBox(dir));
    const RenderSettings rs = test::smallSettings(32, 32, 16, 2);
    const Image pt = test::renderPt(scene, test::smallSettings(32, 32, 256, 2));
    for (bool radiance : {false, true})
        for (LookupRate rate : {LookupRate::PerSample, LookupRate::PerPixel}) {
            CacheModeSettings cs;
            cs.lookups = rate;
            const Image cached = test::renderCacheMode(scene, radiance, 0, rs, cs).image;
            for (auto [x0, x1] : {std::pair(2, 12), std::pair(20, 30)}) {
                const Color3f a = floorMean(cached, x0, x1), e = floorMean(pt, x0, x1);
                INFO("radiance " << radiance << ", columns " << x0 << "-" << x1 << ": cache " << a.transpose() << ", pt " << e.transpose());
                // Every channel, the dark ones included: the planning albedo (the brightest texel) would be off by 4-20x there.
                CHECK(((a - e).abs() / e).maxCoeff() < 0.08f);
            }
        }
}
