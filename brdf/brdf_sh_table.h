// BRDF SH coefficient tables for radiance caching (Krivanek et al. 2005; docs/algorithms.md §2.3):
//   f_lm(wo) = integral over the hemisphere of f_r(wi, wo) cos(theta_i) Y_lm(wi) dwi,
// so L_o(wo) = sum_lm lambda_lm f_lm(wo) for incoming radiance with SH coefficients lambda (local frame).
//
// The table holds f_lm(theta_o, phi_o = 0) on theta_o nodes; any phi_o is reached by the
// z-rotation f(theta_o, phi_o) = D(Rz(phi_o)) f(theta_o, 0) (valid for isotropic BRDFs).
// Only the cos(m phi) coefficients (m >= 0) are stored: every BRDF of brdf/ (diffuse, Phong, GGX)
// is symmetric about the plane of incidence, so at phi_o = 0 the m < 0 coefficients vanish.
// The lookup still returns all n^2 coefficients.
//
// The band-limit error e_n(theta_o) is the relative L2 error of the order-n reconstruction of the
// cosine-weighted lobe g(wi) = f_r(wi, wo) cos(theta_i) (zero below the horizon), by Parseval:
//   e_n^2 = (||g||^2 - sum_{l<n} sum_m f_lm^2) / ||g||^2.
// It decides whether records of order n can represent a material's glossy reflection.
//
// Quadrature: Gauss-Legendre in theta_i over [0, pi/2] x uniform phi_i, with the phi sums done once
// per theta_i as Fourier cosine sums, so the cost is O(nTheta nPhi order) per theta_o node.
// Lobes narrower than the node spacing (about 0.7 deg by default: Phong e >~ 5000, GGX alpha <~ 0.01)
// are under-resolved; their coefficients are then inaccurate but finite, and their band-limit
// error stays close to 100%, which is the right verdict (no order represents them).
#pragma once

#include "core/scene/bsdf.h"

#include <Eigen/Core>

#include <vector>

namespace trc {

struct BrdfShOptions {
    int thetaOCount = 0;   ///< theta_o nodes over [0, pi/2]; default 0 = 8 order + 8 (see buildBrdfShTable)
    int thetaICount = 128; ///< Gauss-Legendre nodes in theta_i over [0, pi/2], default 128
    int phiICount = 256;   ///< uniform phi_i nodes over [0, 2 pi), default 256
};

struct BrdfShTable {
    int order = 0;       ///< bands 0..order-1
    int thetaOCount = 0; ///< nodes theta_o,k = (k + 1/2) (pi/2) / thetaOCount
    /// f_lm at phi_o = 0, m >= 0 only: coeffs[(k * zonalCount + zonalIndex(l, m)) * 3 + channel].
    std::vector<float> coeffs;
    /// ||g||^2 per node and channel: lobeNormSq[k * 3 + c].
    std::vector<double> lobeNormSq;
    /// e_n per node, order n = 1..order, channel: bandLimitErr[(k * order + n - 1) * 3 + c].
    std::vector<double> bandLimitErr;

    int zonalCount() const { return order * (order + 1) / 2; }
    /// Index of (l, m >= 0) among the stored coefficients.
    static int zonalIndex(int l, int m) { return l * (l + 1) / 2 + m; }
    double nodeTheta(int k) const;
};

/// The lobe of one outgoing direction (theta_o, phi_o = 0), projected to bands 0..order-1.
struct BrdfShLobe {
    std::vector<Eigen::Array3d> zonal; ///< f_lm, m >= 0, at BrdfShTable::zonalIndex(l, m)
    Eigen::Array3d normSq = Eigen::Array3d::Zero(); ///< ||g||^2
    /// Band-limit error e_n, n = 1..order, at bandLimitErr[n - 1].
    std::vector<Eigen::Array3d> bandLimitErr;
};

/// Projects the cosine-weighted lobe of `bsdf` at theta_o (radians, phi_o = 0) onto bands 0..order-1.
BrdfShLobe projectBrdfLobe(const Bsdf &bsdf, int order, double thetaO, const BrdfShOptions &options = {});

/// Builds the table of `bsdf` for `order` bands (1 <= order <= 41), once per material at scene load.
/// Cost: about thetaOCount x (thetaICount phiICount) BRDF evaluations plus as many Fourier sums of
/// `order` terms; measured 0.5-1.5 s per material at order 30 on the 2-core development machine (docs/sh.md).
/// Default thetaOCount = 8 order + 8. Table error (tested against brute-force quadrature, Phong e <= 100,
/// GGX alpha >= 0.1, theta_o <= 89.5 deg, orders <= 30): relative L2 error of the n^2 coefficients <= 2e-5
/// (measured <= 6e-6), below the band-limit error of every lobe whose band-limit error exceeds float precision.
BrdfShTable buildBrdfShTable(const Bsdf &bsdf, int order, const BrdfShOptions &options = {});

/// Interpolation weights on uniform nodes (node k at coordinate u = k): weight w[i] for node first + i, i < count.
struct NodeStencil {
    int first = 0;
    int count = 0; ///< 2 (linear) or 4 (cubic)
    double w[4] = {0, 0, 0, 0};
};
/// Cubic (4-point Lagrange) weights at u on `nodes` >= 4 nodes; the stencil is clamped inside [0, nodes - 1], so it
/// extrapolates where u is outside [1, nodes - 2] (docs/algorithms.md §2.3).
NodeStencil cubicStencil(double u, int nodes);
/// Linear weights at u clamped to [0, nodes - 1], nodes >= 2.
NodeStencil linearStencil(double u, int nodes);
/// The theta_o stencils of the table's lookups: cubic for the coefficients (theta_o clamped to [0, pi/2]), linear for
/// the band-limit error (clamped to the nodes' range).
NodeStencil thetaOCubicStencil(const BrdfShTable &table, double thetaO);
NodeStencil thetaOLinearStencil(const BrdfShTable &table, double thetaO);

/// All order^2 coefficients f_lm(theta_o, phi_o), RGB interleaved: out[shIndex(l, m) * 3 + c].
/// Cubic (4-point Lagrange) interpolation in theta_o, then the z-rotation by phi_o. theta_o is clamped to the
/// table's range [0, pi/2]: a view below the horizon reflects nothing, which is the caller's to apply.
void brdfShCoefficients(const BrdfShTable &table, double thetaO, double phiO, float *out);
std::vector<float> brdfShCoefficients(const BrdfShTable &table, double thetaO, double phiO);

/// Band-limit error e_n (1 <= n <= table.order) at theta_o, per channel (linear in theta_o between nodes).
Eigen::Array3d bandLimitError(const BrdfShTable &table, int n, double thetaO);

} // namespace trc
