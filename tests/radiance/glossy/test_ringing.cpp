// Ringing of the radiance cache's glossy term (docs/algorithms.md §2.7): a record's outgoing radiance from a small
// light, sum_lm lambda_lm f_lm(wo) at the record's SH order, against the exact integral of the light times the BRDF.
#include "brdf/brdf_sh_table.h"
#include "brdf/material_table.h"
#include "core/sh/sh_basis.h"
#include "tests/support/test_util.h"


#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <map>

using namespace trc;

namespace {

/// A small light: a cap of half-angle `half` about direction (thetaS, phi = 0) of radiance 1, as quadrature points
/// (direction, solid angle) on a polar grid about its axis.
struct Cap {
    std::vector<Eigen::Vector3d> dirs;
    std::vector<double> dOmega;
};

Cap smallLight(double thetaS, double half, int rings = 16, int sectors = 48) {
    const Eigen::Vector3d axis(std::sin(thetaS), 0.0, std::cos(thetaS)), u(std::cos(thetaS), 0.0, -std::sin(thetaS)), v(0.0, 1.0, 0.0);
    Cap c;
    for (int i = 0; i < rings; ++i) {
        const double c0 = std::cos(half * i / rings), c1 = std::cos(half * (i + 1) / rings), ct = 0.5 * (c0 + c1), st = std::sqrt(1.0 - ct * ct);
        for (int j = 0; j < sectors; ++j) {
            const double p = 2.0 * M_PI * (j + 0.5) / sectors;
            c.dirs.push_back(ct * axis + st * (std::cos(p) * u + std::sin(p) * v));
            c.dOmega.push_back((c0 - c1) * 2.0 * M_PI / sectors);
        }
    }
    return c;
}

/// The glossy materials of the shipped scenes, by scene and name.
std::map<std::string, Material> shippedGlossyMaterials() {
    std::map<std::string, Material> out;
    for (const auto &e : std::filesystem::directory_iterator(test::sourcePath("scenes")))
        if (e.path().extension() == ".json") {
            const Scene scene = loadScene(e.path().string());
            for (size_t i = 0; i < scene.materials.size(); ++i)
                if (!scene.materials[i].isEmitter() && scene.materials[i].bsdf->isGlossy())
                    out.emplace(e.path().stem().string() + ":" + scene.materials[i].name, scene.materials[i]);
        }
    return out;
}

/// SH windows against ringing (Sloan's sigma factors), sigma_l for band l of an order-n series: none, Hanning
/// (1 + cos(pi l / n)) / 2, Lanczos sinc(pi l / n).
enum class Window { None, Hanning, Lanczos };

double sigma(Window w, int l, int n) {
    const double x = M_PI * l / n;
    if (w == Window::Hanning) return 0.5 * (1.0 + std::cos(x));
    if (w == Window::Lanczos) return l == 0 ? 1.0 : std::sin(x) / x;
    return 1.0;
}

/// The worst excess of the record's reflection over the exact one, over the views where the exact one is dark
/// (below 5% of its peak), as a fraction of that peak: L_o = max(0, sum_lm sigma_l lambda_lm f_lm(wo)) (docs/algorithms.md
/// §2.3, the clamp included) against the integral of the light times f cos (channel 0).
double ringing(const Material &material, const BrdfShTable &table, Window window, double thetaS) {
    const int order = table.order;
    const Cap light = smallLight(thetaS, 5.0 * M_PI / 180.0);
    std::vector<double> lambda(size_t(order * order), 0.0), y(lambda.size());
    for (size_t k = 0; k < light.dirs.size(); ++k) {
        shEvalBasis(order - 1, light.dirs[k], y.data());
        for (size_t i = 0; i < y.size(); ++i) lambda[i] += y[i] * light.dOmega[k];
    }
    double peak = 0.0, worst = 0.0;
    std::vector<std::pair<double, double>> views; // (exact, record's)
    for (int a = 0; a < 86; a += 3)
        for (int b = 0; b < 360; b += 6) {
            const double to = a * M_PI / 180.0, po = b * M_PI / 180.0;
            const Eigen::Vector3f wo(float(std::sin(to) * std::cos(po)), float(std::sin(to) * std::sin(po)), float(std::cos(to)));
            double exact = 0.0, cached = 0.0;
            for (size_t k = 0; k < light.dirs.size(); ++k)
                if (light.dirs[k].z() > 0.0) exact += material.bsdf->eval(light.dirs[k].cast<float>(), wo)[0] * light.dirs[k].z() * light.dOmega[k];
            const std::vector<float> f = brdfShCoefficients(table, to, po);
            for (int l = 0; l < order; ++l)
                for (int m = -l; m <= l; ++m) cached += sigma(window, l, order) * lambda[size_t(shIndex(l, m))] * f[size_t(shIndex(l, m)) * 3];
            views.emplace_back(exact, std::max(0.0, cached));
            peak = std::max(peak, exact);
        }
    for (const auto &[exact, cached] : views)
        if (exact < 0.05 * peak) worst = std::max(worst, cached - exact);
    return worst / peak;
}

} // namespace

TEST_CASE("ringing: at SH order 16 a record's glossy reflection of a small light stays within 5% of its peak where the exact one is dark",
          "[radiance][ringing]") {
    // A light of 5 degrees radius at 17 and 40 degrees from the normal, seen from every view up to 85 degrees. The
    // default order 8, and order 8 with the Hanning and Lanczos windows, are reported (WARN), not asserted: lobes of
    // GGX alpha <= 0.1 exceed the bound at order 8 with or without a window (docs/algorithms.md §2.7).
    for (const auto &[name, material] : shippedGlossyMaterials()) {
        const BrdfShTable eight = buildBrdfShTable(*material.bsdf, 8), sixteen = buildBrdfShTable(*material.bsdf, 16);
        for (double thetaS : {0.3, 0.7}) {
            const double r16 = ringing(material, sixteen, Window::None, thetaS);
            WARN(name << ", light at " << thetaS << " rad, worst excess / peak: order 8 " << ringing(material, eight, Window::None, thetaS) << ", Hanning "
                      << ringing(material, eight, Window::Hanning, thetaS) << ", Lanczos " << ringing(material, eight, Window::Lanczos, thetaS)
                      << ", order 16 " << r16);
            CHECK(r16 <= 0.05);
        }
    }
}
