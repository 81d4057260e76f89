// The auxiliary values (AOVs) a denoiser takes beside the colour, at the first
// surface a camera sample hits: its albedo and its shading normal
// (docs/algorithms.md §8.4). renderImage averages them over a pixel's samples
// with the colour's box filter.
#pragma once

#include "core/render/shading.h"

namespace trc {

struct SampleAov {
    Color3f albedo = Color3f::Zero();   ///< directional albedo toward the camera; 1 on an emitter; 0 when the ray escapes
    Vector3f normal = Vector3f::Zero(); ///< world-space shading normal, on the camera's side; 0 when the ray escapes
};

/// The AOVs of a camera sample whose first hit is sp; nullptr: the ray left the scene.
SampleAov firstHitAov(const ShadingPoint *sp);

} // namespace trc
