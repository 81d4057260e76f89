// The directional albedo of a specular lobe, tabulated over cos(theta_o): the
// integral of f_s(wi, wo) cos(theta_i) over the hemisphere, estimated at each
// node by a fixed stratified quadrature that draws wi from the lobe's own
// sampler (docs/algorithms.md §7.5). Deterministic: the same table every run.
#pragma once

#include "core/scene/bsdf.h"

#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace trc {

class LobeAlbedoTable {
public:
    /// Nodes in cos(theta_o), evenly spaced over [0, 1] (the first moved to kGrazingCos).
    static constexpr int kNodes = 33;
    /// Stratified samples per node: kStrataU x kStrataV, finer in u.x, which both samplers map through a root
    /// (Phong's cos = u^(1/(e+1)), GGX's disk radius sqrt(u)) whose steep start a midpoint rule resolves slowly.
    static constexpr int kStrataU = 128, kStrataV = 32;
    /// cos(theta_o) of the first node: the lobe at 90 degrees has no samples above the surface.
    static constexpr float kGrazingCos = 1e-3f;

    /// f_s(wi, wo) cos(theta_i) / pdf_s(wi) of the lobe's sample for wo from u (zero when it fails).
    using SampleWeight = std::function<Color3f(const Vector3f &wo, const Point2f &u)>;
    explicit LobeAlbedoTable(const SampleWeight &weight);

    /// The albedo at cos(theta_o) by linear interpolation between nodes; cos <= 0 reads the grazing node.
    Color3f at(float cosThetaO) const;

private:
    std::array<Color3f, kNodes> nodes_;
};

/// A specular lobe's directional albedo at unit colour over its lobe parameter p (GGX alpha, Phong exponent), shared by
/// a textured material's per-point BSDFs (docs/algorithms.md §7.8): unit-specular BSDFs at nodes p_k = exp(logMin + k logStep),
/// each with its own table (built on first use), linear in log p between them and clamped to the nodes' range.
class LobeAlbedoGrid {
public:
    LobeAlbedoGrid() = default;
    LobeAlbedoGrid(std::vector<std::shared_ptr<const Bsdf>> nodes, float logMin, float logStep);
    /// Unit-colour albedo of the lobe with parameter p toward cos(theta_o); zero for a grid without nodes.
    Color3f at(float p, float cosThetaO) const;

private:
    std::vector<std::shared_ptr<const Bsdf>> nodes_;
    float logMin_ = 0.0f, logStep_ = 1.0f;
};

} // namespace trc
