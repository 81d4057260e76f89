#include "brdf/brdf_sh_table.h"
#include "brdf/ggx.h"
#include "brdf/roughness_sh_table.h"
#include "core/sh/sh_basis.h"
#include "core/util/timer.h"
#include "tests/support/brdf_quadrature.h"
#include "tests/support/test_sh_util.h"

#include <catch2/catch.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>

using namespace trc;

namespace {

// Coloured lobes; in the blue channel the diffuse term dominates, so the Lambert-specular cross terms weigh there.
const Color3f kDiffuse(0.35f, 0.12f, 0.8f), kSpecular(0.95f, 0.64f, 0.04f);

/// Relative L2 error over all channels of RGB-interleaved coefficients a against b.
double relativeL2Rgb(const std::vector<float> &a, const std::vector<float> &b) {
    double d2 = 0, n2 = 0;
    for (size_t k = 0; k < b.size(); ++k) {
        d2 += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
        n2 += double(b[k]) * b[k];
    }
    return std::sqrt(d2 / n2);
}

/// The unit-specular lobe at (alpha, theta_o, phi_o = 0) from the roughness table, as RGB-interleaved coefficients.
std::vector<float> specularRgb(const RoughnessShTable &t, double alpha, double thetaO) {
    return roughnessShCoefficients(t, Color3f::Zero(), Color3f::Ones(), alpha, thetaO, 0.0);
}

/// Midway (in log alpha) between every pair of neighbouring nodes, against a table built there, over theta_o = 0..85 deg
/// in 5-degree steps: the worst relative L2 error of the coefficients and the worst absolute error of e_n, n = order.
struct MidpointErrors {
    double coeffs = 0.0, bandLimit = 0.0;
    double worstAlpha = 0.0, worstThetaDeg = 0.0;
};
MidpointErrors midpointErrors(const RoughnessShTable &t, const std::vector<BrdfShTable> &mid) {
    MidpointErrors e;
    for (size_t i = 0; i + 1 < t.alphas.size(); ++i) {
        const double alpha = std::sqrt(t.alphas[i] * t.alphas[i + 1]);
        for (int deg = 0; deg <= 85; deg += 5) {
            const double thetaO = deg * M_PI / 180.0;
            const double err = relativeL2Rgb(specularRgb(t, alpha, thetaO), brdfShCoefficients(mid[i], thetaO, 0.0));
            if (err > e.coeffs) {
                e.coeffs = err;
                e.worstAlpha = alpha;
                e.worstThetaDeg = deg;
            }
            const double be = roughnessBandLimitError(t, Color3f::Zero(), Color3f::Ones(), alpha, t.order, thetaO)[0];
            e.bandLimit = std::max(e.bandLimit, std::abs(be - bandLimitError(mid[i], t.order, thetaO)[0]));
        }
    }
    return e;
}

/// Tables of GGX(0, 1, alpha) built directly midway between the nodes of t.
std::vector<BrdfShTable> midpointTables(const RoughnessShTable &t) {
    std::vector<BrdfShTable> mid(t.alphas.size() - 1);
    tbb::parallel_for(size_t(0), mid.size(), [&](size_t i) {
        mid[i] = buildBrdfShTable(GGX(Color3f::Zero(), Color3f::Ones(), float(std::sqrt(t.alphas[i] * t.alphas[i + 1]))), t.order);
    });
    return mid;
}

} // namespace

TEST_CASE("roughness SH table at an alpha node equals the BRDF SH table of that coloured GGX built directly", "[sh][brdf][roughness]") {
    // f_lm = d L_lm + s S_lm (docs/algorithms.md §2.3.1): at a node the alpha weights are (0, 1, 0, 0), so what is left is
    // the linear split, the analytic Lambert part, the theta_o interpolation and the phi_o rotation of the direct table.
    const int order = 8;
    const RoughnessShTable t = buildRoughnessShTable(order);
    REQUIRE(t.alphas.front() == 0.05);
    REQUIRE(t.alphas.back() == 1.0);
    PCG32 rng(5, 11);
    double worst = 0, worstBand = 0;
    for (size_t i : {size_t(0), size_t(1), t.alphas.size() / 2, t.alphas.size() - 1}) {
        const BrdfShTable direct = buildBrdfShTable(GGX(kDiffuse, kSpecular, float(t.alphas[i])), order);
        for (double thetaO : {0.0, direct.nodeTheta(7), 0.7, 1.3, double(degToRad(89.9f))}) {
            const double phiO = 2 * M_PI * test::nextDouble(rng);
            const std::vector<float> a = roughnessShCoefficients(t, kDiffuse, kSpecular, t.alphas[i], thetaO, phiO), b = brdfShCoefficients(direct, thetaO, phiO);
            const double err = relativeL2Rgb(a, b);
            worst = std::max(worst, err);
            INFO("alpha " << t.alphas[i] << " theta_o " << thetaO << " phi_o " << phiO << ": relative L2 " << err);
            CHECK(err <= 2e-6);
            for (int n = 1; n <= order; ++n) {
                const Eigen::Array3d e = roughnessBandLimitError(t, kDiffuse, kSpecular, t.alphas[i], n, thetaO), ref = bandLimitError(direct, n, thetaO);
                worstBand = std::max(worstBand, (e - ref).abs().maxCoeff());
                INFO("band-limit error, order " << n << ": " << e.transpose() << " direct " << ref.transpose());
                CHECK((e - ref).abs().maxCoeff() <= 1e-4);
            }
        }
    }
    std::printf("roughness SH table at the nodes: coefficients within %.2e (relative L2), band-limit errors within %.2e\n", worst, worstBand);
}

TEST_CASE("roughness SH table lookups: a lower order is the prefix, the reflection is the dot product, the build is the same on one thread",
          "[sh][brdf][roughness]") {
    const int order = 6;
    RoughnessShOptions options;
    options.nodeRatio = 2.0;
    const RoughnessShTable t = buildRoughnessShTable(order, options);
    const double alpha = 0.23, thetaO = 0.8, phiO = 2.1;
    const std::vector<float> full = roughnessShCoefficients(t, kDiffuse, kSpecular, alpha, thetaO, phiO);
    const std::vector<float> low = roughnessShCoefficients(t, kDiffuse, kSpecular, alpha, thetaO, phiO, 3);
    REQUIRE(low.size() == 9 * 3);
    for (size_t k = 0; k < low.size(); ++k) CHECK(low[k] == full[k]);
    // roughnessShReflect: d sum L lambda + s sum S lambda equals sum lambda f with the RGB coefficients.
    PCG32 rng(3, 9);
    std::vector<float> lambda(full.size()), scratch(size_t(order) * order);
    for (float &v : lambda) v = float(test::nextDouble(rng) - 0.3);
    Eigen::Array3d dot = Eigen::Array3d::Zero();
    for (int k = 0; k < order * order; ++k)
        for (int c = 0; c < 3; ++c) dot[c] += double(lambda[size_t(k) * 3 + c]) * full[size_t(k) * 3 + c];
    const Color3f reflected = roughnessShReflect(t, lambda.data(), order, kDiffuse, kSpecular, alpha, thetaO, phiO, scratch.data());
    for (int c = 0; c < 3; ++c) CHECK(reflected[c] == Approx(dot[c]).margin(1e-6));
    // The nodes are built in parallel, each serially into its own slot: one thread gives the same bits.
    tbb::task_arena one(1);
    const RoughnessShTable serial = one.execute([&] { return buildRoughnessShTable(order, options); });
    REQUIRE(serial.specular.size() == t.specular.size());
    for (size_t i = 0; i < t.specular.size(); ++i) {
        CHECK(serial.alphas[i] == t.alphas[i]);
        CHECK(serial.specular[i].coeffs == t.specular[i].coeffs);
        CHECK(serial.specular[i].bandLimitErr == t.specular[i].bandLimitErr);
    }
}

TEST_CASE("roughness SH table midway between alpha nodes is within 1e-3 of a table built there (cubic in log alpha) and linear is not",
          "[sh][brdf][roughness]") {
    // The default grid (node ratio 1.2, 18 nodes over [0.05, 1]); docs/algorithms.md §2.3.1 gives the measured errors:
    // cubic <= 7e-4 at orders 8 and 12 (worst in the last interval, where the stencil is one-sided), linear about 2e-2.
    for (int order : {8, 12}) {
        RoughnessShTable t = buildRoughnessShTable(order);
        const std::vector<BrdfShTable> mid = midpointTables(t);
        const MidpointErrors cubic = midpointErrors(t, mid);
        t.interpolation = RoughnessInterpolation::Linear;
        const MidpointErrors linear = midpointErrors(t, mid);
        std::printf("roughness SH table, order %d, %zu nodes: midway errors cubic %.2e (alpha %.3f, theta_o %.0f deg), linear %.2e; "
                    "band-limit error within %.4f (cubic), %.4f (linear)\n",
                    order, t.alphas.size(), cubic.coeffs, cubic.worstAlpha, cubic.worstThetaDeg, linear.coeffs, cubic.bandLimit, linear.bandLimit);
        INFO("order " << order);
        CHECK(cubic.coeffs <= 1e-3);
        CHECK(cubic.bandLimit <= 0.01);
        CHECK(linear.coeffs > 1e-3);
    }
}

TEST_CASE("roughness SH table matches brute-force quadrature of f cos Y_lm at random alpha, theta_o and phi_o", "[sh][brdf][roughness]") {
    // Independent of brdf/: GGX(d, s, alpha) evaluated and projected per channel by tests/support/brdf_quadrature.h.
    // Between nodes the alpha interpolation (<= 1e-3, the case above) dominates; at a node alpha >= 0.1 the table's
    // own bound, 2e-5 (docs/algorithms.md §2.3), holds.
    const int order = 8;
    const RoughnessShTable t = buildRoughnessShTable(order);
    PCG32 rng(23, 7);
    double worst[2] = {0, 0};
    for (int i = 0; i < 6; ++i) {
        const bool node = i >= 4;
        const double alpha = node ? t.alphas[size_t(6 + 5 * (i - 4))] : 0.05 * std::pow(20.0, test::nextDouble(rng));
        const double thetaO = test::nextDouble(rng) * degToRad(85.0f), phiO = 2 * M_PI * test::nextDouble(rng);
        const GGX ggx(kDiffuse, kSpecular, float(alpha));
        const std::vector<float> f = roughnessShCoefficients(t, kDiffuse, kSpecular, alpha, thetaO, phiO);
        for (int c = 0; c < 3; ++c) {
            const double err = test::relativeL2(f, test::bruteForceCoefficients(ggx, order, thetaO, phiO, 200, 512, c), c);
            INFO("alpha " << alpha << (node ? " (a node)" : "") << " theta_o " << thetaO << " phi_o " << phiO << " channel " << c << ": relative L2 " << err);
            CHECK(err <= (node ? 2e-5 : 1e-3));
            worst[node] = std::max(worst[node], err);
        }
    }
    std::printf("roughness SH table against brute force: within %.2e between nodes, %.2e at nodes\n", worst[0], worst[1]);
}

TEST_CASE("roughness SH table clamps alpha and theta_o to its range and gives zeros for non-finite input", "[sh][brdf][roughness]") {
    const int order = 5;
    RoughnessShOptions options;
    options.alphaMin = 0.1;
    options.alphaMax = 0.6;
    const RoughnessShTable t = buildRoughnessShTable(order, options);
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    auto at = [&](double alpha, double thetaO, double phiO) { return roughnessShCoefficients(t, kDiffuse, kSpecular, alpha, thetaO, phiO); };
    const std::vector<float> lo = at(0.1, 0.5, 1.0), hi = at(0.6, 0.5, 1.0);
    for (double alpha : {0.05, 1e-6, 0.0, -1.0, -inf}) CHECK(at(alpha, 0.5, 1.0) == lo);
    for (double alpha : {0.61, 2.0, 1e30, inf}) CHECK(at(alpha, 0.5, 1.0) == hi);
    CHECK(at(0.3, 3.0, 1.0) == at(0.3, 0.5 * M_PI, 1.0));
    CHECK(at(0.3, inf, 1.0) == at(0.3, 0.5 * M_PI, 1.0));
    CHECK(at(0.3, -inf, 1.0) == at(0.3, 0.0, 1.0));
    CHECK(roughnessBandLimitError(t, kDiffuse, kSpecular, 0.01, 3, 0.4)[0] == roughnessBandLimitError(t, kDiffuse, kSpecular, 0.1, 3, 0.4)[0]);
    // NaN alpha or theta_o, an infinite phi_o, a non-finite colour: zeros, a zero reflection and a zero band-limit error.
    const std::vector<float> zeros(size_t(order) * order * 3, 0.0f);
    const Color3f bad(1.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f), big(std::numeric_limits<float>::infinity(), 0.0f, 0.0f);
    CHECK(at(nan, 0.5, 1.0) == zeros);
    CHECK(at(0.3, nan, 1.0) == zeros);
    CHECK(at(0.3, 0.5, inf) == zeros);
    CHECK(at(0.3, 0.5, nan) == zeros);
    CHECK(roughnessShCoefficients(t, bad, kSpecular, 0.3, 0.5, 1.0) == zeros);
    CHECK(roughnessShCoefficients(t, kDiffuse, big, 0.3, 0.5, 1.0) == zeros);
    std::vector<float> one(size_t(order) * order, 1.0f), lambda(size_t(order) * order * 3, 1.0f), scratch(one.size());
    roughnessSpecularCoefficients(t, nan, 0.5, 1.0, one.data());
    for (float v : one) CHECK(v == 0.0f);
    CHECK((roughnessShReflect(t, lambda.data(), order, kDiffuse, kSpecular, nan, 0.5, 1.0, scratch.data()) == 0.0f).all());
    CHECK((roughnessBandLimitError(t, kDiffuse, kSpecular, nan, 3, 0.4) == 0.0).all());
    CHECK((roughnessBandLimitError(t, bad, kSpecular, 0.3, 3, 0.4) == 0.0).all());
    // Orders and options outside their ranges are refused.
    CHECK_THROWS_AS(roughnessShCoefficients(t, kDiffuse, kSpecular, 0.3, 0.5, 1.0, order + 1), std::invalid_argument);
    CHECK_THROWS_AS(roughnessBandLimitError(t, kDiffuse, kSpecular, 0.3, 0, 0.4), std::invalid_argument);
    CHECK_THROWS_AS(buildRoughnessShTable(0), std::invalid_argument);
    CHECK_THROWS_AS(buildRoughnessShTable(42), std::invalid_argument);
    for (auto bad : {std::pair<double, double>{0.0, 1.0}, {0.5, 0.5}, {0.1, inf}, {nan, 1.0}}) {
        RoughnessShOptions o;
        o.alphaMin = bad.first;
        o.alphaMax = bad.second;
        CHECK_THROWS_AS(buildRoughnessShTable(2, o), std::invalid_argument);
    }
    RoughnessShOptions ratio;
    ratio.nodeRatio = 1.0;
    CHECK_THROWS_AS(buildRoughnessShTable(2, ratio), std::invalid_argument);
}

TEST_CASE("roughness SH table: build seconds and midway errors against the node ratio, measured", "[.measure][roughness]") {
    // Prints the figures of docs/algorithms.md §2.3.1: `build/release/trc_tests "[.measure][roughness]"`.
    // Wall seconds, and the CPU seconds of all threads (std::clock), which a machine shared with other work inflates less.
    for (int order : {8, 12}) {
        const Timer timer;
        const std::clock_t cpu = std::clock();
        const RoughnessShTable t = buildRoughnessShTable(order);
        std::printf("order %d: %zu nodes built in %.2f s wall, %.2f CPU-s (%d threads)\n", order, t.alphas.size(), timer.seconds(),
                    double(std::clock() - cpu) / CLOCKS_PER_SEC, tbb::this_task_arena::max_concurrency());
    }
    // A lookup per shading point: roughnessShReflect against the per-material path of outgoingRadiance (brdfShCoefficients
    // of one table, then the dot product), both at order 8 on the same random views.
    {
        const int order = 8, calls = 200000;
        const RoughnessShTable t = buildRoughnessShTable(order);
        const BrdfShTable direct = buildBrdfShTable(GGX(kDiffuse, kSpecular, 0.2f), order);
        PCG32 rng(1, 2);
        std::vector<float> lambda(size_t(order) * order * 3), scratch(lambda.size());
        for (float &v : lambda) v = float(test::nextDouble(rng));
        std::vector<std::array<double, 3>> views(1024);
        for (auto &v : views) v = {0.05 * std::pow(20.0, test::nextDouble(rng)), 1.5 * test::nextDouble(rng), 6.28 * test::nextDouble(rng)};
        double sink = 0;
        std::clock_t cpu = std::clock();
        for (int i = 0; i < calls; ++i) {
            const auto &v = views[size_t(i) & 1023];
            sink += roughnessShReflect(t, lambda.data(), order, kDiffuse, kSpecular, v[0], v[1], v[2], scratch.data())[0];
        }
        const double perPoint = double(std::clock() - cpu) / CLOCKS_PER_SEC / calls;
        cpu = std::clock();
        for (int i = 0; i < calls; ++i) {
            const auto &v = views[size_t(i) & 1023];
            brdfShCoefficients(direct, v[1], v[2], scratch.data());
            Eigen::Array3d L = Eigen::Array3d::Zero();
            for (int k = 0; k < order * order; ++k)
                for (int c = 0; c < 3; ++c) L[c] += double(lambda[size_t(k) * 3 + c]) * double(scratch[size_t(k) * 3 + c]);
            sink += L[0];
        }
        const double perMaterial = double(std::clock() - cpu) / CLOCKS_PER_SEC / calls;
        std::printf("order 8 lookup + dot: roughnessShReflect %.0f ns, brdfShCoefficients + dot %.0f ns (CPU; %g)\n", perPoint * 1e9, perMaterial * 1e9, sink);
    }
    for (int order : {4, 8, 12, 16})
        for (double ratio : {1.5, 1.3, 1.2, 1.15}) {
            RoughnessShOptions options;
            options.nodeRatio = ratio;
            RoughnessShTable t = buildRoughnessShTable(order, options);
            const std::vector<BrdfShTable> mid = midpointTables(t);
            const MidpointErrors cubic = midpointErrors(t, mid);
            t.interpolation = RoughnessInterpolation::Linear;
            const MidpointErrors linear = midpointErrors(t, mid);
            std::printf("order %2d ratio %.2f (%2zu nodes): coefficients cubic %.2e (alpha %.3f, theta_o %2.0f) linear %.2e | e_n cubic %.4f linear %.4f\n",
                        order, ratio, t.alphas.size(), cubic.coeffs, cubic.worstAlpha, cubic.worstThetaDeg, linear.coeffs, cubic.bandLimit, linear.bandLimit);
        }
}
