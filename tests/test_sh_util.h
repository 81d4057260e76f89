// Helpers shared by the SH tests: random directions and rotations in double.
#pragma once

#include "core/rng.h"

#include <Eigen/Geometry>

#include <cmath>

namespace trc::test {

/// Uniform double in [0, 1) with 53 random bits.
inline double nextDouble(PCG32 &rng) {
    const uint64_t hi = rng.nextUInt() >> 5, lo = rng.nextUInt() >> 6;
    return (double(hi) * 67108864.0 + double(lo)) * 0x1p-53;
}

/// Uniform direction on the sphere.
inline Eigen::Vector3d randomDirection(PCG32 &rng) {
    const double z = 1.0 - 2.0 * nextDouble(rng), phi = 2.0 * M_PI * nextDouble(rng);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
}

/// Uniform random rotation (Shoemake 1992, uniform unit quaternion).
inline Eigen::Matrix3d randomRotation(PCG32 &rng) {
    const double u1 = nextDouble(rng), u2 = 2 * M_PI * nextDouble(rng), u3 = 2 * M_PI * nextDouble(rng);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)).normalized().toRotationMatrix();
}

} // namespace trc::test
