#include "brdf/ggx.h"
#include "brdf/material_table.h"
#include "tests/support/cache_render.h"
#include "tests/support/render_util.h"
#include "tests/support/test_util.h"

#include <catch2/catch.hpp>

using namespace trc;

namespace {

/// A camera at (0, 0, 3) looking down -z at a quad in z = 0 of material `m` spanning x in [x0, 5], y in [-5, 5].
Scene planeScene(const std::string &material, float x0 = -5.0f, int size = 8) {
    return parseScene(R"({
      "camera": {"resolution": [)" + std::to_string(size) + ", " + std::to_string(size) + R"(], "fov": 20, "keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
      "materials": {"m": )" + material + R"(, "light": {"type": "emitter", "radiance": [2, 2, 2]}},
      "objects": [{"name": "plane", "quad": {"origin": [)" + std::to_string(x0) + R"(, -5, 0], "edge_u": [)" + std::to_string(5.0f - x0) +
                          R"(, 0, 0], "edge_v": [0, 10, 0]}, "material": "m"},
                  {"name": "lamp", "quad": {"origin": [-1, -1, 4], "edge_u": [0, 2, 0], "edge_v": [2, 0, 0]}, "material": "light"}]})",
                      "plane.json");
}

FrameResult renderPtFrame(const Scene &scene, const RenderSettings &rs, int threads = 2) {
    RenderThreads t(threads);
    Accel accel(scene);
    return renderFrame(accel, 0, rs, nullptr);
}

bool sameImage(const Image &a, const Image &b) {
    return a.width == b.width && a.height == b.height &&
           std::equal(a.pixels.begin(), a.pixels.end(), b.pixels.begin(), [](const Color3f &p, const Color3f &q) { return (p == q).all(); });
}

} // namespace

TEST_CASE("the albedo layer of a diffuse plane filling the view is its reflectance, the normal layer its normal", "[render][aov]") {
    const FrameResult r = renderPtFrame(planeScene(R"({"type": "diffuse", "albedo": [0.2, 0.5, 0.8]})"), test::smallSettings(8, 8, 4, 1));
    REQUIRE(r.albedo.width == 8);
    REQUIRE(r.normal.height == 8);
    for (size_t i = 0; i < r.albedo.pixels.size(); ++i) {
        INFO("pixel " << i << " albedo " << r.albedo.pixels[i].transpose() << " normal " << r.normal.pixels[i].transpose());
        // Every sample sees the plane: the mean of four equal values is that value exactly.
        CHECK((r.albedo.pixels[i] == Color3f(0.2f, 0.5f, 0.8f)).all());
        CHECK((r.normal.pixels[i].matrix() - Vector3f(0, 0, 1)).norm() <= 1e-6f);
    }
}

TEST_CASE("pixels whose samples escape have albedo and normal 0, the mean normal is not renormalized, and an emitter seen directly has albedo 1", "[render][aov]") {
    // The plane covers x >= 0 only: the left columns look into nothing.
    const FrameResult r = renderPtFrame(planeScene(R"({"type": "diffuse", "albedo": [0.3, 0.3, 0.3]})", 0.0f), test::smallSettings(8, 8, 4, 1));
    for (int y = 0; y < 8; ++y) {
        CHECK((r.albedo.at(0, y) == 0.0f).all());
        CHECK((r.normal.at(0, y) == 0.0f).all());
        CHECK((r.albedo.at(7, y) == 0.3f).all());
    }
    // 9 columns: the middle one straddles the plane's edge. Its normal is the mean of the samples' unit normals and
    // of the escaped samples' zeros, not renormalized: shorter than 1, by the fraction of samples that hit (as the albedo).
    const FrameResult edge = renderPtFrame(planeScene(R"({"type": "diffuse", "albedo": [0.5, 0.5, 0.5]})", 0.0f, 9), test::smallSettings(9, 9, 16, 1));
    int straddling = 0;
    for (int y = 0; y < 9; ++y) {
        const float length = edge.normal.at(4, y).matrix().norm();
        INFO("row " << y << ": normal length " << length << ", albedo " << edge.albedo.at(4, y).x());
        CHECK(length > 0.0f);
        CHECK(length < 1.0f);
        CHECK(edge.albedo.at(4, y).x() == Approx(0.5f * length).epsilon(1e-6));
        straddling += length > 0.0f && length < 1.0f;
    }
    CHECK(straddling == 9);
    const FrameResult e = renderPtFrame(planeScene(R"({"type": "emitter", "radiance": [5, 1, 0]})"), test::smallSettings(8, 8, 4, 1));
    for (const Color3f &a : e.albedo.pixels) CHECK((a == 1.0f).all());
}

TEST_CASE("the albedo layer of a GGX plane seen at 60 degrees is the brute-force directional albedo toward the camera", "[render][aov]") {
    // Camera far away on a narrow cone (fov 0.5 degrees) at 60 degrees from the normal: every sample sees wo at ~60 degrees.
    const Scene scene = parseScene(R"({
      "camera": {"resolution": [4, 4], "fov": 0.5, "keys": [{"eye": [0, -17.320508, 10], "target": [0, 0, 0]}]},
      "materials": {"m": {"type": "ggx", "diffuse": [0.1, 0.2, 0.05], "specular": [0.9, 0.6, 0.3], "alpha": 0.35}},
      "objects": [{"name": "plane", "quad": {"origin": [-50, -50, 0], "edge_u": [100, 0, 0], "edge_v": [0, 100, 0]}, "material": "m"}]})",
                                   "ggx-plane.json");
    const FrameResult r = renderPtFrame(scene, test::smallSettings(4, 4, 4, 0));
    // rho(wo) = integral of f(wi, wo) cos(theta_i) over the hemisphere, by a midpoint rule in (cos theta_i, phi_i).
    const GGX ggx(Color3f(0.1f, 0.2f, 0.05f), Color3f(0.9f, 0.6f, 0.3f), 0.35f);
    const Vector3f wo(std::sin(float(M_PI / 3)), 0.0f, 0.5f);
    Eigen::Array3d rho = Eigen::Array3d::Zero();
    const int nMu = 2000, nPhi = 400;
    for (int i = 0; i < nMu; ++i) {
        const double mu = (i + 0.5) / nMu, sinT = std::sqrt(1 - mu * mu);
        for (int j = 0; j < nPhi; ++j) {
            const double phi = 2 * M_PI * (j + 0.5) / nPhi;
            const Vector3f wi(float(sinT * std::cos(phi)), float(sinT * std::sin(phi)), float(mu));
            rho += (ggx.eval(wi, wo) * wi.z()).cast<double>();
        }
    }
    rho *= 2 * M_PI / (double(nMu) * nPhi);
    for (const Color3f &a : r.albedo.pixels)
        for (int c = 0; c < 3; ++c) {
            INFO("channel " << c << ": layer " << a[c] << ", quadrature " << rho[c]);
            CHECK(double(a[c]) == Approx(rho[c]).epsilon(5e-3));
        }
    // Below the diffuse + specular colours: a rough lobe at 60 degrees loses some light (Fresnel 1, single scattering).
    CHECK((r.albedo.pixels[0] < Color3f(1.0f, 0.8f, 0.35f)).all());
}

TEST_CASE("the AOV layers are the same in pt, diffuse and radiance modes and for 1 and 2 threads", "[render][aov]") {
    const Scene scene = loadScene(test::sourcePath("tests/scenes/ggx-spheres.json"));
    const RenderSettings rs = test::smallSettings(24, 20, 2, 1);
    const FrameResult pt1 = renderPtFrame(scene, rs, 1), pt2 = renderPtFrame(scene, rs, 2);
    const FrameResult diffuse = test::renderCacheMode(scene, false, 0, rs), radiance = test::renderCacheMode(scene, true, 0, rs, {}, 1);
    for (const FrameResult *r : {&pt2, &diffuse, &radiance}) {
        CHECK(sameImage(pt1.albedo, r->albedo));
        CHECK(sameImage(pt1.normal, r->normal));
    }
    // The scene has surfaces of several albedos and normals, not one value everywhere.
    size_t differing = 0;
    for (size_t i = 1; i < pt1.albedo.pixels.size(); ++i) differing += !(pt1.albedo.pixels[i] == pt1.albedo.pixels[0]).all();
    CHECK(differing > 0);
}

TEST_CASE("a material vote goes to the material most samples hit, a tie to the one hit first, none to -1", "[render][aov]") {
    MaterialVote v;
    CHECK(v.winner() == -1);
    for (int m : {2, -1, -1, 2, 2}) v.add(m);
    CHECK(v.winner() == 2);
    v.clear();
    for (int m : {3, 1, 1, 3}) v.add(m);
    CHECK(v.winner() == 3);
    v.clear();
    for (int m : {-1, 0, -1}) v.add(m);
    CHECK(v.winner() == -1);
}

TEST_CASE("the material layer names each pixel's material: two planes of different materials and an escaped corner", "[render][aov]") {
    // Plane "a" (diffuse) covers x <= 0, plane "b" (GGX) the quadrant x >= 0, y <= 0; the quadrant x > 0, y > 0 looks into
    // nothing. 8 x 8 pixels, the edges on pixel borders: every sample of a pixel sees the same thing.
    const Scene scene = parseScene(R"({
      "camera": {"resolution": [8, 8], "fov": 20, "keys": [{"eye": [0, 0, 3], "target": [0, 0, 0]}]},
      "materials": {"light": {"type": "emitter", "radiance": [2, 2, 2]}, "b": {"type": "ggx", "diffuse": [0.1, 0.1, 0.1], "specular": [0.8, 0.8, 0.8], "alpha": 0.2},
                    "a": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
      "objects": [{"name": "left", "quad": {"origin": [-5, -5, 0], "edge_u": [5, 0, 0], "edge_v": [0, 10, 0]}, "material": "a"},
                  {"name": "right", "quad": {"origin": [0, -5, 0], "edge_u": [5, 0, 0], "edge_v": [0, 5, 0]}, "material": "b"},
                  {"name": "lamp", "quad": {"origin": [-1, -1, 4], "edge_u": [0, 2, 0], "edge_v": [2, 0, 0]}, "material": "light"}]})",
                                   "two-planes.json");
    auto nameOf = [&](float id) { return id < 0.0f ? std::string("(escaped)") : scene.materials[size_t(id)].name; };
    const RenderSettings rs = test::smallSettings(8, 8, 4, 1);
    const FrameResult pt = renderPtFrame(scene, rs), radiance = test::renderCacheMode(scene, true, 0, rs, {}, 1);
    for (const FrameResult *r : {&pt, &radiance})
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                const Color3f m = r->material.at(x, y);
                INFO("pixel (" << x << ", " << y << "): " << m.transpose());
                CHECK((m == Color3f::Constant(m.x())).all()); // one value in every channel
                CHECK(m.x() == std::round(m.x()));
                // Row 0 is the top of the image (+y): the escaped quadrant is top right.
                CHECK(nameOf(m.x()) == (x < 4 ? "a" : y < 4 ? "(escaped)" : "b"));
            }
    // The colour does not depend on the layer: escaped pixels are black, the others lit.
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) CHECK((pt.image.at(x, y) > 0.0f).all() == !(x >= 4 && y < 4));
}
