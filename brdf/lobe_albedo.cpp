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

LobeAlbedoGrid::LobeAlbedoGrid(std::vector<std::shared_ptr<const Bsdf>> nodes, float logMin, float logStep)
    : nodes_(std::move(nodes)), logMin_(logMin), logStep_(logStep) {}

Color3f LobeAlbedoGrid::at(float p, float cosThetaO) const {
    if (nodes_.empty()) return Color3f::Zero();
    const float c = std::clamp(cosThetaO, 0.0f, 1.0f);
    const Vector3f wo(std::sqrt(1.0f - c * c), 0.0f, c);
    if (nodes_.size() == 1) return nodes_[0]->directionalAlbedo(wo);
    // Linear in log p between the two nodes around p, clamped to the nodes' range (docs/algorithms.md §7.8).
    const float x = std::clamp((std::log(p) - logMin_) / logStep_, 0.0f, float(nodes_.size() - 1));
    const size_t k = std::min(size_t(x), nodes_.size() - 2);
    const float t = x - float(k);
    return (1.0f - t) * nodes_[k]->directionalAlbedo(wo) + t * nodes_[k + 1]->directionalAlbedo(wo);
}

} // namespace trc
