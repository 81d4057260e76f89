// Textured albedo in the cache modes (docs/algorithms.md §7.8): the irradiance records hold irradiance, and each
// shaded point multiplies it by its own texel's albedo, so a two-colour floor shows both colours as path tracing does.
#include "radiance/plan/cache_plan.h"
#include "tests/support/cache_render.h"
#include "tests/support/png_util.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

namespace {

/// A diffuse floor whose albedo is the two-texel floor.png: red-ish on its left half (x < 0), blue-ish on its right.
const nlohmann::json kTexturedDiffuse = {{"type", "diffuse"}, {"albedo", {{"texture", "floor.png"}, {"filter", "nearest"}, {"wrap", "clamp"}}}};

/// A closed white box (y up) with a floor of material `floor`; floor.png and rough.png (alpha 0.2 | 0.6) beside it.
std::string texturedBox(const test::TempDir &dir, const nlohmann::json &floor = kTexturedDiffuse) {
    test::writeFile(dir.file("floor.png"), test::pngBytes(2, 1, 3, {220, 40, 10, 10, 50, 210}));
    test::writeFile(dir.file("rough.png"), test::pngBytes(2, 1, 1, {51, 153}));
    auto quad = [](const std::string &name, const char *mat, std::vector<float> o, std::vector<float> u, std::vector<float> v) {
        return nlohmann::json{{"name", name}, {"material", mat}, {"quad", {{"origin", o}, {"edge_u", u}, {"edge_v", v}}}};
    };
    nlohmann::json j = {
        {"camera", {{"resolution", {32, 32}}, {"fov", 50}, {"keys", {{{"frame", 0}, {"eye", {0, 1.2, 2.2}}, {"target", {0, 0, 0}}, {"up", {0, 1, 0}}}}}}},
        {"materials",
         {{"white", {{"type", "diffuse"}, {"albedo", {0.8, 0.8, 0.8}}}},
          {"floor", floor}}},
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

TEST_CASE("a textured GGX floor in radiance mode is the same floor split into two uniform halves, read through two tables", "[texture][cache]") {
    test::TempDir dir;
    auto texture = [](const char *file, float scale) {
        return nlohmann::json{{"texture", file}, {"scale", scale}, {"filter", "nearest"}, {"wrap", "clamp"}};
    };
    const nlohmann::json ggx = {{"type", "ggx"}, {"diffuse", texture("floor.png", 0.5f)}, {"specular", texture("floor.png", 0.5f)}, {"alpha", texture("rough.png", 1.0f)}};
    const Scene textured = loadScene(texturedBox(dir, ggx));
    const int floor = textured.objects[0].materialOf(0);
    for (const MaterialPlan &p : planMaterials(textured, PlanSettings()))
        if (p.materialIndex == floor) CHECK(p.kind == CacheKind::Radiance);
    // The texels' values as uniform materials on two quads covering the floor's halves (sRGB 220, 40, 10 and 10, 50, 210; alpha 51 and 153).
    auto linear = [](int r, int g, int b) { return std::vector<float>{srgbToLinear(r / 255.0f) * 0.5f, srgbToLinear(g / 255.0f) * 0.5f, srgbToLinear(b / 255.0f) * 0.5f}; };
    nlohmann::json split = nlohmann::json::parse(test::readFile(texturedBox(dir, ggx)));
    split["materials"]["left"] = {{"type", "ggx"}, {"diffuse", linear(220, 40, 10)}, {"specular", linear(220, 40, 10)}, {"alpha", 0.2}};
    split["materials"]["right"] = {{"type", "ggx"}, {"diffuse", linear(10, 50, 210)}, {"specular", linear(10, 50, 210)}, {"alpha", 0.6}};
    split["objects"][0] = {{"name", "floor-left"}, {"material", "left"}, {"quad", {{"origin", {-1, 0, 1}}, {"edge_u", {1, 0, 0}}, {"edge_v", {0, 0, -2}}}}};
    split["objects"].push_back({{"name", "floor-right"}, {"material", "right"}, {"quad", {{"origin", {0, 0, 1}}, {"edge_u", {1, 0, 0}}, {"edge_v", {0, 0, -2}}}}});
    const Scene halves = loadScene(test::writeFile(dir.file("halves.json"), split.dump()));
    CacheModeSettings cs;
    cs.lookups = LookupRate::PerSample; // a uniform material's pixel would share its term among its samples
    const RenderSettings rs = test::smallSettings(32, 32, 8, 2);
    const Image a = test::renderCacheMode(textured, true, 0, rs, cs).image, b = test::renderCacheMode(halves, true, 0, rs, cs).image;
    for (auto [x0, x1] : {std::pair(2, 12), std::pair(20, 30)}) {
        const Color3f ma = floorMean(a, x0, x1), mb = floorMean(b, x0, x1);
        INFO("columns " << x0 << "-" << x1 << ": textured " << ma.transpose() << ", halves " << mb.transpose());
        CHECK(((ma - mb).abs() / mb).maxCoeff() < 0.01f);
    }
}

TEST_CASE("a constant texture through the table over roughness renders as the uniform material's own table", "[texture][cache]") {
    test::TempDir dir;
    test::writeFile(dir.file("one.png"), test::pngBytes(1, 1, 1, {255}));
    const nlohmann::json uniform = {{"type", "ggx"}, {"diffuse", {0.3, 0.2, 0.1}}, {"specular", {0.6, 0.5, 0.4}}, {"alpha", 0.3}};
    nlohmann::json textured = uniform;
    textured["alpha"] = {{"texture", "one.png"}, {"scale", 0.3}};
    const Scene a = loadScene(texturedBox(dir, uniform)), b = loadScene(texturedBox(dir, textured));
    REQUIRE(b.materials[size_t(b.objects[0].materialOf(0))].textured);
    const RenderSettings rs = test::smallSettings(32, 32, 4, 2);
    CacheModeSettings cs;
    cs.lookups = LookupRate::PerSample; // the uniform material's pixel would share its term among its samples
    const Image ia = test::renderCacheMode(a, true, 0, rs, cs).image, ib = test::renderCacheMode(b, true, 0, rs, cs).image;
    // The same records (the BSDF at every point is the same), read through two tables: 7.7e-4 apart at most (§2.3.1).
    double worst = 0.0, differ = 0.0;
    for (size_t i = 0; i < ia.pixels.size(); ++i) {
        const double d = double((ia.pixels[i] - ib.pixels[i]).abs().maxCoeff()), m = double(ia.pixels[i].maxCoeff());
        if (m > 1e-3) worst = std::max(worst, d / m);
        differ += d > 0.0;
    }
    CHECK(worst < 5e-3);
    CHECK(differ > 0); // two tables, not one
}
