#include "brdf/roughness_sh_table.h"

#include "brdf/ggx.h"
#include "core/sh/sh_basis.h"
#include "core/sh/sh_rotation.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trc {

namespace {

/// ||g_L||^2 of the unit Lambertian lobe g_L = cos(theta_i) / pi over the hemisphere: (1 / pi^2) (2 pi / 3)
/// (docs/algorithms.md §2.3.1).
const double kLambertNormSq = 2.0 / (3.0 * M_PI);
/// <g_L, g_S> = (1 / pi) integral cos(theta) g_S = (1 / pi) sqrt(4 pi / 3) S_10, since g_S vanishes below the horizon and
/// cos(theta) = sqrt(4 pi / 3) Y_10 (docs/algorithms.md §2.3.1): the factor of S_10.
const double kLambertCross = 2.0 / std::sqrt(3.0 * M_PI);

/// L_l0 = z_l / pi = 2 sqrt((2l + 1) / (4 pi)) I_l, I_l = integral_0^1 x P_l(x) dx by the moment recurrence
/// I_l = I_{l-2} (3 - l) / (l + 2), I_0 = 1/2, I_1 = 1/3 (Ramamoorthi & Hanrahan 2001's clamped cosine; docs/algorithms.md §2.5, 2.3.1).
std::vector<double> lambertZonal(int order) {
    std::vector<double> moment(static_cast<size_t>(order)), out(static_cast<size_t>(order));
    for (int l = 0; l < order; ++l) {
        moment[size_t(l)] = l == 0 ? 0.5 : l == 1 ? 1.0 / 3.0 : moment[size_t(l - 2)] * (3.0 - l) / (l + 2.0);
        out[size_t(l)] = 2.0 * std::sqrt((2.0 * l + 1.0) / (4.0 * M_PI)) * moment[size_t(l)];
    }
    return out;
}

int lookupOrder(const RoughnessShTable &table, int order) {
    if (order == 0) return table.order;
    if (order < 1 || order > table.order) throw std::invalid_argument("roughness SH table: order " + std::to_string(order) + " outside [1, " + std::to_string(table.order) + "]");
    return order;
}

/// A NaN roughness or theta_o, or a non-finite phi_o, reflects nothing (the header's contract).
bool usable(double alpha, double thetaO, double phiO) { return !std::isnan(alpha) && !std::isnan(thetaO) && std::isfinite(phiO); }
bool usable(const Color3f &diffuse, const Color3f &specular) { return diffuse.isFinite().all() && specular.isFinite().all(); }

/// The alpha stencil of the table's interpolation at alpha (clamped to the grid).
NodeStencil alphaStencil(const RoughnessShTable &table, double alpha) {
    const double u = table.nodeCoordinate(alpha);
    const int nodes = int(table.alphas.size());
    return table.interpolation == RoughnessInterpolation::Cubic ? cubicStencil(u, nodes) : linearStencil(u, nodes);
}

/// Calls emit(l, m, S_lm) for the unit-specular lobe at (alpha, theta_o, phi_o = 0), m >= 0, l < n: the cubic theta_o
/// stencil of brdfShCoefficients on every node of the alpha stencil, weighted by the alpha weights (docs/algorithms.md §2.3.1).
template <class Emit> void specularZonal(const RoughnessShTable &table, double alpha, double thetaO, int n, Emit emit) {
    const NodeStencil sa = alphaStencil(table, alpha);
    const BrdfShTable &first = table.specular[size_t(sa.first)];
    const NodeStencil st = thetaOCubicStencil(first, thetaO);
    const int zonal = first.zonalCount();
    // The combined weights w_a w_s of the (alpha node, theta_o node) pairs and their rows of channel-0 coefficients.
    double w[16];
    const float *row[16];
    int terms = 0;
    for (int a = 0; a < sa.count; ++a)
        for (int s = 0; s < st.count; ++s, ++terms) {
            w[terms] = sa.w[a] * st.w[s];
            row[terms] = table.specular[size_t(sa.first + a)].coeffs.data() + size_t(st.first + s) * zonal * 3;
        }
    for (int l = 0; l < n; ++l)
        for (int m = 0; m <= l; ++m) {
            const int z = BrdfShTable::zonalIndex(l, m) * 3;
            double v = 0.0;
            for (int k = 0; k < terms; ++k) v += w[k] * row[k][z];
            emit(l, m, v);
        }
}

} // namespace

double RoughnessShTable::nodeCoordinate(double alpha) const {
    const double last = double(alphas.size() - 1);
    // u = (N - 1) log(alpha / alpha_min) / log(alpha_max / alpha_min), alpha clamped to the grid (docs/algorithms.md §2.3.1).
    const double u = std::log(std::clamp(alpha, alphas.front(), alphas.back()) / alphas.front()) / std::log(alphas.back() / alphas.front()) * last;
    return std::clamp(u, 0.0, last);
}

RoughnessShTable buildRoughnessShTable(int order, const RoughnessShOptions &options) {
    if (order < 1 || order > kShMaxBand + 1) throw std::invalid_argument("roughness SH table: order " + std::to_string(order) + " outside [1, 41]");
    const double lo = options.alphaMin, hi = options.alphaMax;
    if (!(lo > 0.0 && hi > lo && std::isfinite(hi))) throw std::invalid_argument("roughness SH table: need 0 < alphaMin < alphaMax < inf");
    if (!(options.nodeRatio > 1.0 && std::isfinite(options.nodeRatio))) throw std::invalid_argument("roughness SH table: nodeRatio must be > 1");
    RoughnessShTable t;
    t.order = order;
    t.interpolation = options.interpolation;
    // alpha_i = alpha_min (alpha_max / alpha_min)^(i / (N - 1)) with the fewest intervals N - 1 (at least 3: the cubic stencil
    // has 4 nodes) whose ratio is at most nodeRatio (docs/algorithms.md §2.3.1).
    const double span = std::log(hi / lo);
    const int intervals = std::max(3, int(std::ceil(span / std::log(options.nodeRatio) - 1e-9)));
    for (int i = 0; i <= intervals; ++i) t.alphas.push_back(i == intervals ? hi : lo * std::exp(span * i / intervals));
    t.lambert = lambertZonal(order);
    // Each node's table is built serially into its own slot, so the result does not depend on the threads.
    t.specular.resize(t.alphas.size());
    tbb::parallel_for(size_t(0), t.alphas.size(), [&](size_t i) {
        t.specular[i] = buildBrdfShTable(GGX(Color3f::Zero(), Color3f::Ones(), float(t.alphas[i])), std::max(order, 2), options.brdf);
    });
    return t;
}

void roughnessSpecularCoefficients(const RoughnessShTable &table, double alpha, double thetaO, double phiO, float *out, int order) {
    const int n = lookupOrder(table, order);
    std::fill(out, out + size_t(n) * n, 0.0f);
    if (!usable(alpha, thetaO, phiO)) return;
    specularZonal(table, alpha, thetaO, n, [&](int l, int m, double v) { out[shIndex(l, m)] = float(v); });
    // f(theta_o, phi_o) = D(Rz(phi_o)) f(theta_o, 0) for an isotropic BRDF (docs/algorithms.md §2.3, 4.5).
    shRotateZ(n - 1, phiO, out, 1);
}

void roughnessShCoefficients(const RoughnessShTable &table, const Color3f &diffuse, const Color3f &specular, double alpha, double thetaO,
                             double phiO, float *out, int order) {
    const int n = lookupOrder(table, order);
    std::fill(out, out + size_t(n) * n * 3, 0.0f);
    if (!usable(alpha, thetaO, phiO) || !usable(diffuse, specular)) return;
    specularZonal(table, alpha, thetaO, n, [&](int l, int m, double v) {
        // f_lm = d L_lm + s S_lm, L zonal: Krivanek et al. 2005 eq. 4's f_lm split by lobe (docs/algorithms.md §2.3.1).
        const double lambert = m == 0 ? table.lambert[size_t(l)] : 0.0;
        for (int c = 0; c < 3; ++c) out[shIndex(l, m) * 3 + c] = float(double(diffuse[c]) * lambert + double(specular[c]) * v);
    });
    // f(theta_o, phi_o) = D(Rz(phi_o)) f(theta_o, 0) for an isotropic BRDF (docs/algorithms.md §2.3, 4.5).
    shRotateZ(n - 1, phiO, out, 3);
}

std::vector<float> roughnessShCoefficients(const RoughnessShTable &table, const Color3f &diffuse, const Color3f &specular, double alpha,
                                           double thetaO, double phiO, int order) {
    const int n = lookupOrder(table, order);
    std::vector<float> out(size_t(n) * n * 3);
    roughnessShCoefficients(table, diffuse, specular, alpha, thetaO, phiO, out.data(), n);
    return out;
}

Color3f roughnessShReflect(const RoughnessShTable &table, const float *lambda, int order, const Color3f &diffuse, const Color3f &specular,
                           double alpha, double thetaO, double phiO, float *scratch) {
    const int n = lookupOrder(table, order);
    if (!usable(alpha, thetaO, phiO) || !usable(diffuse, specular)) return Color3f::Zero();
    roughnessSpecularCoefficients(table, alpha, thetaO, phiO, scratch, n);
    // L_o = sum_lm lambda_lm f_lm (Krivanek et al. 2005, eq. 4) = d sum_l L_l0 lambda_l0 + s sum_lm S_lm lambda_lm (docs/algorithms.md §2.3.1).
    Eigen::Array3d lambert = Eigen::Array3d::Zero(), spec = Eigen::Array3d::Zero();
    for (int l = 0; l < n; ++l)
        for (int c = 0; c < 3; ++c) lambert[c] += table.lambert[size_t(l)] * double(lambda[shIndex(l, 0) * 3 + c]);
    for (int i = 0; i < n * n; ++i)
        for (int c = 0; c < 3; ++c) spec[c] += double(scratch[i]) * double(lambda[i * 3 + c]);
    return (diffuse.cast<double>() * lambert + specular.cast<double>() * spec).cast<float>();
}

Eigen::Array3d roughnessBandLimitError(const RoughnessShTable &table, const Color3f &diffuse, const Color3f &specular, double alpha, int n,
                                       double thetaO) {
    if (n < 1 || n > table.order) throw std::invalid_argument("roughnessBandLimitError: order " + std::to_string(n) + " outside the table");
    if (!usable(alpha, thetaO, 0.0) || !usable(diffuse, specular)) return Eigen::Array3d::Zero();
    // The unit-specular lobe's ||g_S||^2, tail ||g_S - P_n g_S||^2 = e_n^2 ||g_S||^2, cross term <g_L, g_S> and cross
    // tail <g_L - P_n g_L, g_S - P_n g_S> = <g_L, g_S> - sum_{l<n} L_l0 S_l0, interpolated in log alpha as the
    // coefficients are and linearly in theta_o as bandLimitError is.
    const NodeStencil sa = alphaStencil(table, alpha);
    const NodeStencil st = thetaOLinearStencil(table.specular[0], thetaO);
    double normS = 0.0, tailS = 0.0, cross = 0.0, tailCross = 0.0;
    for (int a = 0; a < sa.count; ++a)
        for (int s = 0; s < 2; ++s) {
            const BrdfShTable &T = table.specular[size_t(sa.first + a)];
            const size_t k = size_t(st.first + s);
            const double w = sa.w[a] * st.w[s], normSq = T.lobeNormSq[k * 3], e = T.bandLimitErr[(k * size_t(T.order) + size_t(n - 1)) * 3];
            const float *f = T.coeffs.data() + k * size_t(T.zonalCount()) * 3;
            double captured = 0.0;
            for (int l = 0; l < n; ++l) captured += table.lambert[size_t(l)] * double(f[BrdfShTable::zonalIndex(l, 0) * 3]);
            const double c = kLambertCross * double(f[BrdfShTable::zonalIndex(1, 0) * 3]);
            normS += w * normSq;
            tailS += w * e * e * normSq;
            cross += w * c;
            tailCross += w * (c - captured);
        }
    double capturedL = 0.0;
    for (int l = 0; l < n; ++l) capturedL += table.lambert[size_t(l)] * table.lambert[size_t(l)];
    const double tailL = kLambertNormSq - capturedL;
    // g = d g_L + s g_S: ||g||^2 and ||g - P_n g||^2 are quadratic in (d, s); e_n^2 is their ratio (Parseval, docs/algorithms.md §2.6).
    Eigen::Array3d err;
    for (int c = 0; c < 3; ++c) {
        const double d = diffuse[c], s = specular[c];
        const double normSq = d * d * kLambertNormSq + 2.0 * d * s * cross + s * s * normS;
        const double tail = d * d * tailL + 2.0 * d * s * tailCross + s * s * tailS;
        err[c] = normSq > 0.0 ? std::sqrt(std::max(0.0, tail) / normSq) : 0.0;
    }
    return err;
}

} // namespace trc
