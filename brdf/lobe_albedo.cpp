#include "brdf/lobe_albedo.h"

#include <algorithm>

namespace trc {

LobeAlbedoTable::LobeAlbedoTable(const SampleWeight &weight) {
    for (int k = 0; k < kNodes; ++k) {
        const float c = std::max(kGrazingCos, float(k) / float(kNodes - 1));
        const Vector3f wo(std::sqrt(std::max(0.0f, 1.0f - c * c)), 0.0f, c);
        // rho_s(wo) = E[f_s cos / pdf_s] over the lobe's samples, at stratum midpoints (docs/algorithms.md §7.5).
        Eigen::Array3d sum = Eigen::Array3d::Zero();
        for (int i = 0; i < kStrataU; ++i)
            for (int j = 0; j < kStrataV; ++j) {
                const Color3f w = weight(wo, Point2f((float(i) + 0.5f) / float(kStrataU), (float(j) + 0.5f) / float(kStrataV)));
                if (isFinite(w)) sum += w.cast<double>();
            }
        nodes_[size_t(k)] = (sum / double(kStrataU * kStrataV)).cast<float>();
    }
}

Color3f LobeAlbedoTable::at(float cosThetaO) const {
    // Linear interpolation in cos(theta_o) between the two nodes around it (docs/algorithms.md §7.5).
    const float x = std::clamp(cosThetaO, 0.0f, 1.0f) * float(kNodes - 1);
    const int k = std::min(int(x), kNodes - 2);
    const float t = x - float(k);
    return (1.0f - t) * nodes_[size_t(k)] + t * nodes_[size_t(k) + 1];
}

} // namespace trc
