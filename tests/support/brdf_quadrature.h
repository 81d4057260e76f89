// Brute-force SH projection of a BRDF lobe for the BRDF SH table tests, independent of brdf/brdf_sh_table.cpp:
// f_lm(wo) = integral over the hemisphere of f_r(wi, wo) cos(theta_i) Y_lm(wi) dwi (docs/algorithms.md §2.3),
// by Gauss-Legendre in cos(theta_i) over [0, 1] x uniform phi_i and the basis evaluated at every node (the
// table integrates in theta_i with other nodes and uses Fourier sums).
#pragma once

#include "core/scene/bsdf.h"
#include "core/sh/gauss_legendre.h"
#include "core/sh/sh_basis.h"

#include <cmath>
#include <vector>

namespace trc::test {

/// All n^2 coefficients f_lm(theta_o, phi_o) of one colour channel of `b`, bands 0..order-1, at shIndex(l, m).
inline std::vector<double> bruteForceCoefficients(const Bsdf &b, int order, double thetaO, double phiO, int nMu = 300, int nPhi = 1024,
                                                  int channel = 0) {
    std::vector<double> f(shCount(order - 1), 0.0), y(f.size()), x, w;
    gaussLegendre(nMu, x, w);
    const Eigen::Vector3f wo(float(std::sin(thetaO) * std::cos(phiO)), float(std::sin(thetaO) * std::sin(phiO)), float(std::cos(thetaO)));
    for (int i = 0; i < nMu; ++i) {
        const double mu = 0.5 * (x[i] + 1), sinT = std::sqrt(1 - mu * mu);
        for (int j = 0; j < nPhi; ++j) {
            const double phi = 2 * M_PI * (j + 0.5) / nPhi;
            const Eigen::Vector3d d(sinT * std::cos(phi), sinT * std::sin(phi), mu);
            const double g = b.eval(d.cast<float>(), wo)[channel] * mu;
            if (g == 0) continue;
            shEvalBasis(order - 1, d, y.data());
            for (size_t k = 0; k < f.size(); ++k) f[k] += 0.5 * w[i] * (2 * M_PI / nPhi) * g * y[k];
        }
    }
    return f;
}

/// Relative L2 error over all coefficients of one channel of RGB-interleaved `table` (table[k * 3 + channel]) against `ref`.
inline double relativeL2(const std::vector<float> &table, const std::vector<double> &ref, int channel = 0) {
    double d2 = 0, n2 = 0;
    for (size_t k = 0; k < ref.size(); ++k) {
        const double d = table[k * 3 + size_t(channel)] - ref[k];
        d2 += d * d;
        n2 += ref[k] * ref[k];
    }
    return std::sqrt(d2 / n2);
}

} // namespace trc::test
