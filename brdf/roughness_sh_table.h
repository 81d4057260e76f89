// BRDF SH coefficients of trc's GGX for a diffuse colour, specular colour and roughness that vary from point to
// point (textured glTF metallic-roughness materials), from one table per scene (docs/algorithms.md §2.3.1).
//
// GGX with Fresnel 1 (brdf/ggx.h) is f = d/pi + s rho_alpha, rho_alpha = D G1 G1 / (4 cos theta_i cos theta_o),
// so its SH coefficients (docs/algorithms.md §2.3) are linear in the two colours:
//   f_lm(wo) = d L_lm + s S_lm(alpha, wo),
// L the Lambertian lobe of unit albedo (analytic and zonal: L_l0 = z_l / pi with z_l the clamped cosine's
// coefficients, the same for every wo) and S(alpha) the GGX lobe of unit specular colour. S is tabulated on a
// geometric grid of alpha nodes, each node a BrdfShTable of GGX(0, 1, alpha_i), and interpolated in log alpha
// (cubic by default), then in theta_o and rotated to phi_o as brdfShCoefficients does.
//
// Range: alpha is clamped to [alphaMin, alphaMax] (default [0.05, 1]) and theta_o to [0, pi/2]. A NaN alpha or
// theta_o, a non-finite phi_o or a non-finite colour gives zero coefficients (a lobe that reflects nothing; its
// band-limit error is 0) rather than NaN.
#pragma once

#include "brdf/brdf_sh_table.h"
#include "core/util/math.h"

#include <vector>

namespace trc {

/// How the unit-specular coefficients are interpolated between alpha nodes, in u = log alpha.
enum class RoughnessInterpolation {
    Linear, ///< between the two nodes around alpha
    Cubic,  ///< 4-point Lagrange on the nodes around alpha (default; the stencil stays inside the grid)
};

struct RoughnessShOptions {
    double alphaMin = 0.05; ///< lowest tabulated roughness (> 0); smaller alpha is clamped to it
    double alphaMax = 1.0;  ///< highest (> alphaMin); larger alpha is clamped to it
    /// Largest ratio alpha_{i+1} / alpha_i of neighbouring nodes; the grid takes the fewest nodes (at least 4) with
    /// a ratio no larger. Default 1.2 (18 nodes over [0.05, 1]): with cubic interpolation the coefficients' relative L2
    /// error midway between nodes, against a table built there, is at most 7.7e-4 for orders 4-16 and theta_o <= 85 deg
    /// (measured; docs/algorithms.md §2.3.1), below the 1e-3 asserted by tests/brdf/test_roughness_sh_table.cpp.
    double nodeRatio = 1.2;
    RoughnessInterpolation interpolation = RoughnessInterpolation::Cubic;
    BrdfShOptions brdf;     ///< quadrature and theta_o nodes of each node's table
};

struct RoughnessShTable {
    int order = 0;                        ///< bands 0..order-1 of the lookups
    RoughnessInterpolation interpolation = RoughnessInterpolation::Cubic;
    /// alpha_i = alphaMin (alphaMax / alphaMin)^(i / (N - 1)), i = 0..N-1, N >= 4 (uniform in log alpha).
    std::vector<double> alphas;
    /// S(alpha_i): buildBrdfShTable of GGX(0, 1, float(alpha_i)), of order max(order, 2) (band 1 gives the
    /// Lambert-specular cross term of the band-limit error); its three channels are equal, channel 0 is read.
    std::vector<BrdfShTable> specular;
    /// L_l0 = z_l / pi, l = 0..order-1: the unit Lambertian lobe's coefficients (m = 0 only, for every wo).
    std::vector<double> lambert;

    /// The node coordinate of alpha (node i at i), alpha clamped to the grid's range.
    double nodeCoordinate(double alpha) const;
};

/// Builds the unit-specular tables S(alpha_i) (the nodes in parallel, each exactly as a serial build: the table is the
/// same for any thread count) and the Lambert coefficients, once per scene, for order 1..41.
/// Cost: N tables of buildBrdfShTable; for the default options measured 1.0-1.2 CPU-s at order 8 and 1.9-2.3 CPU-s at
/// order 12 (2.7-5.4 s wall on the 2-core development machine under load; docs/algorithms.md §2.3.1).
RoughnessShTable buildRoughnessShTable(int order, const RoughnessShOptions &options = {});

/// The unit-specular lobe S_lm(alpha, theta_o, phi_o), bands 0..n-1 with n = order (0: the table's; at most the
/// table's: a lower order is the prefix), ONE channel: out[shIndex(l, m)], n^2 floats.
void roughnessSpecularCoefficients(const RoughnessShTable &table, double alpha, double thetaO, double phiO, float *out, int order = 0);

/// All n^2 coefficients of GGX(diffuse, specular, alpha), f_lm = diffuse L_lm + specular S_lm, RGB interleaved:
/// out[shIndex(l, m) * 3 + c] (as brdfShCoefficients), n = order (0: the table's).
void roughnessShCoefficients(const RoughnessShTable &table, const Color3f &diffuse, const Color3f &specular, double alpha, double thetaO,
                             double phiO, float *out, int order = 0);
std::vector<float> roughnessShCoefficients(const RoughnessShTable &table, const Color3f &diffuse, const Color3f &specular, double alpha,
                                           double thetaO, double phiO, int order = 0);

/// sum_lm lambda_lm f_lm(theta_o, phi_o) for GGX(diffuse, specular, alpha) and incoming radiance lambda (RGB interleaved,
/// lambda[shIndex(l, m) * 3 + c], bands 0..order-1, order <= the table's) without forming the RGB coefficients:
///   diffuse sum_l L_l0 lambda_l0 + specular sum_lm S_lm lambda_lm   (docs/algorithms.md §2.3, 2.3.1).
/// Unclamped (the caller clamps at 0 and handles views below the horizon). scratch holds order^2 floats.
Color3f roughnessShReflect(const RoughnessShTable &table, const float *lambda, int order, const Color3f &diffuse, const Color3f &specular,
                           double alpha, double thetaO, double phiO, float *scratch);

/// Band-limit error e_n (docs/algorithms.md §2.6) of GGX(diffuse, specular, alpha) at theta_o, per channel, 1 <= n <= order:
/// exact in the two colours (the norms and tails of L and S combine, docs/algorithms.md §2.3.1), linear in theta_o and
/// log alpha between nodes. For the specular lobe alone pass diffuse 0, specular 1.
Eigen::Array3d roughnessBandLimitError(const RoughnessShTable &table, const Color3f &diffuse, const Color3f &specular, double alpha, int n,
                                       double thetaO);

} // namespace trc
