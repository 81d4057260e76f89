// The auxiliary values (AOVs) beside the colour, at the first surface a camera
// sample hits: its albedo and its shading normal, which a denoiser takes
// (docs/algorithms.md §8.4), and its material, which error analyses group
// pixels by. renderImage averages the first two over a pixel's samples with the
// colour's box filter and takes the majority of the third.
#pragma once

#include "core/render/shading.h"

#include <utility>
#include <vector>

namespace trc {

struct SampleAov {
    Color3f albedo = Color3f::Zero();   ///< directional albedo toward the camera; 1 on an emitter; 0 when the ray escapes
    Vector3f normal = Vector3f::Zero(); ///< world-space shading normal, on the camera's side; 0 when the ray escapes
    int material = -1;                  ///< index in Scene::materials; -1 when the ray escapes
};

/// The AOVs of a camera sample whose first hit is sp; nullptr: the ray left the scene.
SampleAov firstHitAov(const ShadingPoint *sp);

/// A pixel's material layer: the material most of its samples' first hits have (docs/algorithms.md §8.4).
class MaterialVote {
public:
    void clear() { votes_.clear(); }
    void add(int material);
    /// The material with the most votes, a tie going to the one voted for first; -1 (escaped) with no votes.
    int winner() const;

private:
    std::vector<std::pair<int, int>> votes_; ///< (material, votes), in the order first voted for
};

} // namespace trc
