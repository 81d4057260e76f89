#include "brdf/brdf_sh_table.h"
#include "brdf/diffuse.h"
#include "brdf/ggx.h"
#include "brdf/phong.h"
#include "core/sh/gauss_legendre.h"
#include "core/sh/sh_basis.h"
#include "tests/support/brdf_quadrature.h"
#include "tests/support/test_sh_util.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace trc;

using test::bruteForceCoefficients;
using test::relativeL2;

TEST_CASE("BRDF SH tables match brute-force quadrature at random theta_o and phi_o within the stated 2e-5", "[sh][brdf]") {
    const Phong phong(Color3f::Constant(0.1f), Color3f::Constant(0.8f), 40.0f);
    const GGX ggx(Color3f::Constant(0.05f), Color3f::Constant(0.9f), 0.2f);
    const Diffuse diffuse(Color3f(0.7f, 0.5f, 0.3f));
    PCG32 rng(17, 4);
    for (const Bsdf *b : {static_cast<const Bsdf *>(&phong), static_cast<const Bsdf *>(&ggx), static_cast<const Bsdf *>(&diffuse)}) {
        const int order = 16;
        const BrdfShTable table = buildBrdfShTable(*b, order);
        for (int i = 0; i < 4; ++i) {
            const double thetaO = test::nextDouble(rng) * degToRad(89.5f), phiO = 2 * M_PI * test::nextDouble(rng);
            const double err = relativeL2(brdfShCoefficients(table, thetaO, phiO), bruteForceCoefficients(*b, order, thetaO, phiO, 200, 512));
            INFO("theta_o " << thetaO << " phi_o " << phiO << " relative L2 error " << err);
            CHECK(err <= 2e-5);
        }
    }
}

TEST_CASE("BRDF SH table lookups past theta_o = 90 deg do not extrapolate: no larger than the lobe at the horizon, albedo in [0, 1]", "[sh][brdf]") {
    // With smooth normals wo can fall below the shading hemisphere (theta_o > 90 deg). The table covers [0, 90 deg]
    // (docs/algorithms.md §2.3); a lookup past it must not run the cubic stencil on into extrapolation.
    const Phong phong(Color3f::Constant(0.1f), Color3f::Constant(0.8f), 40.0f);
    const GGX ggx(Color3f::Constant(0.05f), Color3f::Constant(0.9f), 0.2f);
    for (const Bsdf *b : {static_cast<const Bsdf *>(&phong), static_cast<const Bsdf *>(&ggx)}) {
        const int order = 8;
        const BrdfShTable table = buildBrdfShTable(*b, order);
        // The lobe just above the horizon by brute force, independent of the table.
        double horizon2 = 0;
        for (double v : bruteForceCoefficients(*b, order, degToRad(89.99f), 0.0, 200, 512)) horizon2 += v * v;
        for (double deg : {90.5, 100.0, 110.0, 120.0, 135.0, 150.0, 180.0}) {
            const std::vector<float> f = brdfShCoefficients(table, deg * M_PI / 180.0, 0.3);
            double norm2 = 0;
            for (int k = 0; k < shCount(order - 1); ++k) norm2 += double(f[size_t(k) * 3]) * f[size_t(k) * 3];
            // 2 sqrt(pi) f_00 is the directional albedo (docs/algorithms.md §2.3): in [0, 1] for these energy-conserving lobes.
            const double albedo = 2 * std::sqrt(M_PI) * f[0];
            INFO("theta_o " << deg << " deg: |f| " << std::sqrt(norm2) << " (brute force at 89.99 deg " << std::sqrt(horizon2) << "), albedo " << albedo);
            CHECK(std::sqrt(norm2) <= 1.01 * std::sqrt(horizon2));
            CHECK(albedo >= 0.0);
            CHECK(albedo <= 1.0);
        }
    }
}

TEST_CASE("BRDF SH table l = 0 term is the directional albedo / (2 sqrt pi)", "[sh][brdf]") {
    const Phong phong(Color3f::Constant(0.3f), Color3f::Constant(0.5f), 20.0f);
    const Diffuse diffuse(Color3f(0.7f, 0.5f, 0.3f));
    const BrdfShTable tp = buildBrdfShTable(phong, 8), td = buildBrdfShTable(diffuse, 8);
    // At normal incidence the Phong lobe lies inside the hemisphere: albedo = diffuse + specular.
    CHECK(brdfShCoefficients(tp, 0.0, 0.0)[0] == Approx(0.8 / (2 * std::sqrt(M_PI))).epsilon(1e-5));
    for (double thetaO : {0.0, 0.4, 1.0, 1.5}) {
        const std::vector<float> f = brdfShCoefficients(td, thetaO, 1.0);
        for (int c = 0; c < 3; ++c) CHECK(f[c] == Approx(diffuse.albedo()[c] / (2 * std::sqrt(M_PI))).epsilon(1e-5));
        // Directional albedo of Phong at theta_o by independent quadrature.
        const double albedo = bruteForceCoefficients(phong, 1, thetaO, 0.0, 400, 1024)[0] * 2 * std::sqrt(M_PI);
        CHECK(brdfShCoefficients(tp, thetaO, 0.3)[0] * 2 * std::sqrt(M_PI) == Approx(albedo).epsilon(2e-5));
    }
}

TEST_CASE("BRDF SH table of Phong at normal incidence equals the analytic zonal coefficients", "[sh][brdf]") {
    // At wo = z the lobe is d/pi cos(theta_i) + s (e+2)/(2 pi) cos^(e+1)(theta_i): its coefficients are zonal,
    // f_l0 = d/pi Z_l(1) + s (e+2)/(2 pi) Z_l(e+1), Z_l(k) = 2 pi sqrt((2l+1)/(4 pi)) integral_0^1 x^k P_l(x) dx.
    const int order = 30;
    for (float e : {1.0f, 10.0f, 50.0f}) {
        const double d = 0.2, s = 0.7;
        const Phong phong(Color3f::Constant(float(d)), Color3f::Constant(float(s)), e);
        const BrdfShTable table = buildBrdfShTable(phong, order);
        const std::vector<float> f = brdfShCoefficients(table, 0.0, 0.0);
        for (int l = 0; l < order; ++l) {
            const double ref = d / M_PI * test::zonalCosPower(l, 1.0) + s * (e + 2) / (2 * M_PI) * test::zonalCosPower(l, e + 1.0);
            INFO("e " << e << " l " << l);
            CHECK(f[shIndex(l, 0) * 3] == Approx(ref).margin(2e-6));
            for (int m = 1; m <= l; ++m) CHECK(std::abs(f[shIndex(l, m) * 3]) + std::abs(f[shIndex(l, -m) * 3]) <= 2e-6);
        }
    }
}

TEST_CASE("BRDF SH table coefficients vanish for m < 0 at phi_o = 0 (symmetry about the plane of incidence)", "[sh][brdf]") {
    const GGX ggx(Color3f::Zero(), Color3f::Ones(), 0.3f);
    const std::vector<double> f = bruteForceCoefficients(ggx, 8, 0.9, 0.0, 200, 512);
    for (int l = 1; l < 8; ++l)
        for (int m = 1; m <= l; ++m) CHECK(std::abs(f[shIndex(l, -m)]) <= 1e-9);
}

TEST_CASE("BRDF SH band-limit error: clamped cosine analytic, zero for no lobe, above 5% for unrepresentable lobes", "[sh][brdf]") {
    const int order = 30;
    // Diffuse: e_n^2 = 1 - sum_{l<n} Z_l(1)^2 / ||cos||^2, ||cos||^2 over the hemisphere = 2 pi / 3.
    const BrdfShTable td = buildBrdfShTable(Diffuse(Color3f::Ones()), order);
    double captured = 0;
    for (int n = 1; n <= order; ++n) {
        captured += std::pow(test::zonalCosPower(n - 1, 1.0), 2);
        const double ref = std::sqrt(std::max(0.0, 1 - captured / (2 * M_PI / 3)));
        CHECK(bandLimitError(td, n, 0.3)[0] == Approx(ref).margin(1e-6));
    }
    // A black material has no lobe: represented exactly.
    CHECK(bandLimitError(buildBrdfShTable(Diffuse(Color3f::Zero()), 4), 4, 0.5)[0] == 0.0);
    // Phong e = 1e5 and GGX alpha = 1e-3 are beyond every order: finite coefficients, and the band-limit
    // error at the highest order, 30, is above the 5% criterion of `trc sh-table`, also at theta_o = 89.99 deg.
    const Phong phong(Color3f::Zero(), Color3f::Ones(), 1e5f);
    const GGX ggx(Color3f::Zero(), Color3f::Ones(), 1e-3f);
    for (const Bsdf *b : {static_cast<const Bsdf *>(&phong), static_cast<const Bsdf *>(&ggx)}) {
        const BrdfShTable t = buildBrdfShTable(*b, order, {64, 128, 256});
        for (float v : t.coeffs) REQUIRE(std::isfinite(v));
        for (double thetaO : {0.0, 0.5, 1.2, double(degToRad(89.99f))}) {
            for (float v : brdfShCoefficients(t, thetaO, 0.4)) REQUIRE(std::isfinite(v));
            const double e = bandLimitError(t, order, thetaO)[0];
            INFO("theta_o " << thetaO << " band-limit error " << e);
            CHECK(std::isfinite(e));
            CHECK(e > 0.05);
        }
    }
    // Glossy tables at grazing theta_o = 89.99 deg stay finite.
    const BrdfShTable tg = buildBrdfShTable(GGX(Color3f::Constant(0.1f), Color3f::Ones(), 0.2f), 10);
    for (float v : brdfShCoefficients(tg, degToRad(89.99f), 2.0)) CHECK(std::isfinite(v));
    CHECK(std::isfinite(bandLimitError(tg, 10, degToRad(89.99f))[0]));
}

namespace {

/// Relative L2 error of the bands l <= L of h(theta) = max(0, cos theta)^e, by brute force (docs/algorithms.md §2.6):
/// h is zonal, h_l0 = 2 pi sqrt((2l + 1)/(4 pi)) c_l with c_l = integral_0^1 x^e P_l(x) dx, and ||h||^2 = 2 pi/(2e + 1), so
///   err^2 = 1 - (2e + 1)/2 sum_{l <= L} (2l + 1) c_l^2.
/// c_l by Gauss-Legendre on [0, 1] (P_l by Bonnet's recurrence), exact for the polynomial x^e P_l (degree e + l <= 2 nodes - 1),
/// or, with `recurrence`, by the moment recurrence of tests/support/test_sh_util.h.
double phongLobeBandLimitError(int e, int L, bool recurrence) {
    std::vector<double> c(size_t(L + 1), 0.0);
    if (recurrence) {
        for (int l = 0; l <= L; ++l) c[size_t(l)] = test::legendreHalfMoment(l, e);
    } else {
        const int nodes = (e + L) / 2 + 8;
        std::vector<double> x, w;
        gaussLegendre(nodes, x, w);
        for (int i = 0; i < nodes; ++i) {
            const double mu = 0.5 * (x[i] + 1.0), weight = 0.5 * w[i] * std::pow(mu, e);
            double p0 = 1.0, p1 = mu; // P_0, P_1
            for (int l = 0; l <= L; ++l) {
                c[size_t(l)] += weight * p0;
                const double p2 = ((2.0 * l + 3.0) * mu * p1 - (l + 1.0) * p0) / (l + 2.0); // (l+2) P_{l+2} = (2l+3) x P_{l+1} - (l+1) P_l
                p0 = p1;
                p1 = p2;
            }
        }
    }
    double captured = 0.0;
    for (int l = 0; l <= L; ++l) captured += (2.0 * l + 1.0) * c[size_t(l)] * c[size_t(l)];
    return std::sqrt(std::max(0.0, 1.0 - (2.0 * e + 1.0) / 2.0 * captured));
}

} // namespace

TEST_CASE("BRDF SH band-limit error matches the Phong lobe table of docs/algorithms.md §2.6 at normal incidence", "[sh][brdf]") {
    // At normal incidence the cosine-weighted Phong lobe of exponent e - 1 is (e + 1)/(2 pi) max(0, cos theta)^e, so its
    // band-limit error is that of max(0, cos)^e (the error is relative: the factor cancels). docs/algorithms.md §2.6
    // tabulates these errors; here every band limit up to 29 of four exponents is checked against the brute force,
    // which is computed two ways.
    for (int e : {20, 40, 80, 160}) {
        const Phong phong(Color3f::Zero(), Color3f::Ones(), float(e - 1));
        const BrdfShLobe lobe = projectBrdfLobe(phong, 30, 0.0);
        for (int L = 0; L < 30; ++L) {
            const double ref = phongLobeBandLimitError(e, L, false);
            INFO("e " << e << " L " << L << ": table " << lobe.bandLimitErr[size_t(L)][0] << ", reference " << ref);
            CHECK(ref == Approx(phongLobeBandLimitError(e, L, true)).margin(1e-6));
            CHECK(lobe.bandLimitErr[size_t(L)][0] == Approx(ref).margin(1e-5)); // measured <= 1e-6
        }
    }
}
