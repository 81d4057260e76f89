// One glTF animation sampler: key times and values of a translation, rotation
// or scale channel, and their interpolation (docs/scene-format.md, glTF):
// LINEAR (rotations by slerp along the shorter arc), STEP (a key holds until
// the next) and CUBICSPLINE (the cubic Hermite curve through the keys with
// their in and out tangents, scaled by the key interval; rotations normalized).
// Before the first key and after the last one the nearest key holds.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace trc {

enum class GltfInterpolation { Linear, Step, CubicSpline };

struct GltfSampler {
    std::vector<double> times;           ///< strictly increasing
    /// Per key: the value (LINEAR, STEP), or in-tangent, value, out-tangent (CUBICSPLINE: 3 entries a key).
    /// 3 components for translation and scale, 4 (x, y, z, w) for a rotation.
    std::vector<Eigen::Vector4d> values;
    GltfInterpolation interpolation = GltfInterpolation::Linear;
    bool rotation = false;               ///< values are unit quaternions (x, y, z, w)

    Eigen::Vector4d eval(double t) const;
};

} // namespace trc
