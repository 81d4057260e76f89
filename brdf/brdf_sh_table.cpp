#include "brdf/brdf_sh_table.h"

#include "core/sh/gauss_legendre.h"
#include "core/sh/sh_basis.h"
#include "core/sh/sh_rotation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trc {

namespace {

/// The quadrature of one build: nodes, weights, cos(m phi) and the Legendre values, shared by all theta_o
/// (docs/algorithms.md §2.3: Gauss-Legendre in theta_i x uniform phi_i, Fourier cosine sums).
struct LobeQuadrature {
    int order, nTheta, nPhi;
    std::vector<double> cosTi, sinTi, wTheta; ///< theta_i nodes, weight includes sin(theta_i) and the [0, pi/2] map
    std::vector<double> cosMPhi;              ///< cos(m phi_p) * (2 pi / nPhi), index p * order + m
    std::vector<Eigen::Vector3f> dirs;        ///< wi at (j, p), index j * nPhi + p
    std::vector<double> legendre;             ///< sqrt(2)^(m>0) Pbar_l^m(cos theta_j), index j * zonal + zonalIndex(l, m)

    LobeQuadrature(int order_, const BrdfShOptions &o) : order(order_), nTheta(o.thetaICount), nPhi(o.phiICount) {
        if (order < 1 || order > kShMaxBand + 1) throw std::invalid_argument("BRDF SH table: order " + std::to_string(order) + " outside [1, 41]");
        if (nTheta < 1 || nPhi < 2 * order) throw std::invalid_argument("BRDF SH table: need thetaICount >= 1 and phiICount >= 2 order");
        std::vector<double> x, w;
        gaussLegendre(nTheta, x, w);
        std::vector<double> p(shCount(order - 1));
        for (int j = 0; j < nTheta; ++j) {
            const double theta = 0.25 * M_PI * (x[j] + 1.0); // [-1, 1] -> [0, pi/2]
            cosTi.push_back(std::cos(theta));
            sinTi.push_back(std::sin(theta));
            // d omega = sin(theta) d theta d phi; d theta = (pi/4) dx.
            wTheta.push_back(w[j] * 0.25 * M_PI * sinTi.back());
            shLegendre(order - 1, cosTi[j], sinTi[j], p.data());
            for (int l = 0; l < order; ++l)
                for (int m = 0; m <= l; ++m) legendre.push_back((m > 0 ? std::sqrt(2.0) : 1.0) * p[shIndex(l, m)]);
        }
        std::vector<double> c, s;
        for (int q = 0; q < nPhi; ++q) {
            const double phi = 2.0 * M_PI * (q + 0.5) / nPhi;
            shCosSinTable(phi, order - 1, c, s);
            for (int m = 0; m < order; ++m) cosMPhi.push_back(c[m] * 2.0 * M_PI / nPhi);
        }
        for (int j = 0; j < nTheta; ++j)
            for (int q = 0; q < nPhi; ++q) {
                const double phi = 2.0 * M_PI * (q + 0.5) / nPhi;
                dirs.emplace_back(float(sinTi[j] * std::cos(phi)), float(sinTi[j] * std::sin(phi)), float(cosTi[j]));
            }
    }

    BrdfShLobe project(const Bsdf &bsdf, double thetaO) const {
        const int zonal = order * (order + 1) / 2;
        BrdfShLobe lobe;
        lobe.zonal.assign(zonal, Eigen::Array3d::Zero());
        const Eigen::Vector3f wo(float(std::sin(thetaO)), 0.0f, float(std::cos(thetaO)));
        std::vector<Eigen::Array3d> G(order);
        for (int j = 0; j < nTheta; ++j) {
            std::fill(G.begin(), G.end(), Eigen::Array3d::Zero());
            Eigen::Array3d sq = Eigen::Array3d::Zero();
            for (int q = 0; q < nPhi; ++q) {
                // g = f_r(wi, wo) cos(theta_i), the cosine-weighted lobe.
                const Eigen::Array3d g = bsdf.eval(dirs[size_t(j) * nPhi + q], wo).cast<double>() * cosTi[j];
                sq += g * g;
                // Fourier cosine sums G_m(theta_j) = sum_p g cos(m phi_p) (2 pi / nPhi).
                const double *cm = &cosMPhi[size_t(q) * order];
                for (int m = 0; m < order; ++m) G[m] += g * cm[m];
            }
            lobe.normSq += wTheta[j] * sq * (2.0 * M_PI / nPhi);
            // f_lm = sum_j w_j sqrt(2)^(m>0) Pbar_l^m(cos theta_j) G_m(theta_j) (docs/algorithms.md §2.3).
            const double *P = &legendre[size_t(j) * zonal];
            for (int l = 0; l < order; ++l)
                for (int m = 0; m <= l; ++m) lobe.zonal[BrdfShTable::zonalIndex(l, m)] += (wTheta[j] * P[BrdfShTable::zonalIndex(l, m)]) * G[m];
        }
        // Parseval: e_n^2 = (||g||^2 - sum_{l<n} |f_l|^2) / ||g||^2; a zero lobe is represented exactly (docs/algorithms.md §2.6).
        Eigen::Array3d captured = Eigen::Array3d::Zero();
        for (int n = 1; n <= order; ++n) {
            const int l = n - 1;
            for (int m = 0; m <= l; ++m) captured += lobe.zonal[BrdfShTable::zonalIndex(l, m)].square();
            Eigen::Array3d e;
            for (int c = 0; c < 3; ++c)
                e[c] = lobe.normSq[c] > 0.0 ? std::sqrt(std::max(0.0, lobe.normSq[c] - captured[c]) / lobe.normSq[c]) : 0.0;
            lobe.bandLimitErr.push_back(e);
        }
        return lobe;
    }
};

} // namespace

double BrdfShTable::nodeTheta(int k) const { return (k + 0.5) * (0.5 * M_PI) / thetaOCount; }

BrdfShLobe projectBrdfLobe(const Bsdf &bsdf, int order, double thetaO, const BrdfShOptions &options) {
    return LobeQuadrature(order, options).project(bsdf, thetaO);
}

BrdfShTable buildBrdfShTable(const Bsdf &bsdf, int order, const BrdfShOptions &options) {
    const LobeQuadrature quad(order, options);
    BrdfShTable t;
    t.order = order;
    t.thetaOCount = options.thetaOCount > 0 ? options.thetaOCount : 8 * order + 8;
    if (t.thetaOCount < 4) throw std::invalid_argument("BRDF SH table: thetaOCount must be >= 4");
    for (int k = 0; k < t.thetaOCount; ++k) {
        const BrdfShLobe lobe = quad.project(bsdf, t.nodeTheta(k));
        for (const Eigen::Array3d &f : lobe.zonal)
            for (int c = 0; c < 3; ++c) t.coeffs.push_back(float(f[c]));
        for (int c = 0; c < 3; ++c) t.lobeNormSq.push_back(lobe.normSq[c]);
        for (const Eigen::Array3d &e : lobe.bandLimitErr)
            for (int c = 0; c < 3; ++c) t.bandLimitErr.push_back(e[c]);
    }
    return t;
}

NodeStencil cubicStencil(double u, int nodes) {
    NodeStencil s;
    s.count = 4;
    s.first = std::clamp(int(std::floor(u)) - 1, 0, nodes - 4);
    // Cubic Lagrange weights on the nodes first .. first + 3 at t = u - first (in node units; docs/algorithms.md §2.3).
    const double t = u - s.first;
    s.w[0] = -(t - 1) * (t - 2) * (t - 3) / 6.0;
    s.w[1] = t * (t - 2) * (t - 3) / 2.0;
    s.w[2] = -t * (t - 1) * (t - 3) / 2.0;
    s.w[3] = t * (t - 1) * (t - 2) / 6.0;
    return s;
}

NodeStencil linearStencil(double u, int nodes) {
    NodeStencil s;
    s.count = 2;
    u = std::clamp(u, 0.0, nodes - 1.0);
    s.first = std::min(int(u), nodes - 2);
    s.w[1] = u - s.first;
    s.w[0] = 1.0 - s.w[1];
    return s;
}

NodeStencil thetaOCubicStencil(const BrdfShTable &table, double thetaO) {
    // Node coordinate u: node k sits at u = k. theta_o is clamped to the table's range [0, pi/2] (past it the cubic
    // would extrapolate), so the 4-node stencil extrapolates by at most half a cell at either end (docs/algorithms.md §2.3).
    return cubicStencil(std::clamp(thetaO, 0.0, 0.5 * M_PI) / (0.5 * M_PI) * table.thetaOCount - 0.5, table.thetaOCount);
}

NodeStencil thetaOLinearStencil(const BrdfShTable &table, double thetaO) {
    return linearStencil(thetaO / (0.5 * M_PI) * table.thetaOCount - 0.5, table.thetaOCount);
}

void brdfShCoefficients(const BrdfShTable &table, double thetaO, double phiO, float *out) {
    const int zonal = table.zonalCount();
    const NodeStencil st = thetaOCubicStencil(table, thetaO);
    std::fill(out, out + size_t(table.order) * table.order * 3, 0.0f);
    for (int l = 0; l < table.order; ++l)
        for (int m = 0; m <= l; ++m)
            for (int c = 0; c < 3; ++c) {
                double v = 0.0;
                for (int s = 0; s < 4; ++s) v += st.w[s] * table.coeffs[(size_t(st.first + s) * zonal + BrdfShTable::zonalIndex(l, m)) * 3 + c];
                out[shIndex(l, m) * 3 + c] = float(v);
            }
    // f(theta_o, phi_o) = D(Rz(phi_o)) f(theta_o, 0) for an isotropic BRDF (docs/algorithms.md §2.3, 4.5).
    shRotateZ(table.order - 1, phiO, out, 3);
}

std::vector<float> brdfShCoefficients(const BrdfShTable &table, double thetaO, double phiO) {
    std::vector<float> out(size_t(table.order) * table.order * 3);
    brdfShCoefficients(table, thetaO, phiO, out.data());
    return out;
}

Eigen::Array3d bandLimitError(const BrdfShTable &table, int n, double thetaO) {
    if (n < 1 || n > table.order) throw std::invalid_argument("bandLimitError: order " + std::to_string(n) + " outside the table");
    const NodeStencil st = thetaOLinearStencil(table, thetaO);
    Eigen::Array3d e;
    for (int c = 0; c < 3; ++c)
        e[c] = st.w[0] * table.bandLimitErr[(size_t(st.first) * table.order + n - 1) * 3 + c] + st.w[1] * table.bandLimitErr[(size_t(st.first + 1) * table.order + n - 1) * 3 + c];
    return e;
}

} // namespace trc
