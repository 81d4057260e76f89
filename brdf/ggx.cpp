#include "brdf/ggx.h"

namespace trc {

float GGX::distribution(const Vector3f &h) const {
    if (h.z() <= 0.0f) return 0.0f;
    const float a2 = alpha_ * alpha_;
    // Walter et al. 2007, eq. 33, written with cos^2 so it stays finite for tiny alpha.
    const float denom = h.z() * h.z() * (a2 - 1.0f) + 1.0f;
    return a2 / (kPi * denom * denom);
}

float GGX::smithG1(const Vector3f &v) const {
    const float cos2 = v.z() * v.z();
    if (cos2 <= 0.0f) return 0.0f;
    const float tan2 = std::max(0.0f, 1.0f - cos2) / cos2;
    // Walter et al. 2007, eq. 34: G1 = 2 / (1 + sqrt(1 + alpha^2 tan^2 theta)).
    return 2.0f / (1.0f + std::sqrt(1.0f + alpha_ * alpha_ * tan2));
}

Color3f GGX::eval(const Vector3f &wi, const Vector3f &wo) const {
    if (!bothAbove(wi, wo)) return Color3f::Zero();
    const Vector3f h = (wi + wo).normalized();
    const float spec = distribution(h) * smithG1(wi) * smithG1(wo) / (4.0f * wi.z() * wo.z());
    return diffuse_ * kInvPi + specular_ * spec;
}

} // namespace trc
