#include "core/scene/gltf_sampler.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace trc {

namespace {

Eigen::Vector4d normalizedQuat(const Eigen::Vector4d &q) {
    const double n = q.norm();
    return n > 0.0 ? Eigen::Vector4d(q / n) : Eigen::Vector4d(0, 0, 0, 1);
}

Eigen::Vector4d slerp(const Eigen::Vector4d &a, const Eigen::Vector4d &b, double s) {
    const Eigen::Quaterniond qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
    const Eigen::Quaterniond q = qa.slerp(s, qb); // Eigen takes the shorter arc
    return Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
}

} // namespace

Eigen::Vector4d GltfSampler::eval(double t) const {
    const bool cubic = interpolation == GltfInterpolation::CubicSpline;
    auto value = [&](size_t k) -> const Eigen::Vector4d & { return values[cubic ? 3 * k + 1 : k]; };
    const size_t n = times.size();
    Eigen::Vector4d out;
    if (n == 0) return rotation ? Eigen::Vector4d(0, 0, 0, 1) : Eigen::Vector4d::Zero();
    if (t <= times.front()) {
        out = value(0);
    } else if (t >= times.back()) {
        out = value(n - 1);
    } else {
        const size_t k1 = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin());
        const size_t k0 = k1 - 1;
        const double dt = times[k1] - times[k0];
        const double s = (t - times[k0]) / dt;
        switch (interpolation) {
        case GltfInterpolation::Step:
            out = value(k0);
            break;
        case GltfInterpolation::Linear:
            out = rotation ? slerp(value(k0), value(k1), s) : Eigen::Vector4d((1.0 - s) * value(k0) + s * value(k1));
            break;
        case GltfInterpolation::CubicSpline: {
            // Hermite basis; the tangents are per second, so they scale by the interval.
            const double s2 = s * s, s3 = s2 * s;
            const Eigen::Vector4d &v0 = values[3 * k0 + 1], &b0 = values[3 * k0 + 2];
            const Eigen::Vector4d &a1 = values[3 * k1], &v1 = values[3 * k1 + 1];
            out = (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * dt * b0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * dt * a1;
            break;
        }
        }
    }
    return rotation ? normalizedQuat(out) : out;
}

} // namespace trc
