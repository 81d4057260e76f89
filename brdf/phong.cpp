#include "brdf/phong.h"

namespace trc {

Color3f Phong::eval(const Vector3f &wi, const Vector3f &wo) const {
    if (!bothAbove(wi, wo)) return Color3f::Zero();
    const Vector3f mirror(-wo.x(), -wo.y(), wo.z());
    const float cosAlpha = wi.dot(mirror);
    // Lafortune & Willems 1994, normalized modified Phong: (e+2)/(2 pi) cos^e(alpha).
    const float lobe = cosAlpha > 0.0f ? (exponent_ + 2.0f) * (0.5f * kInvPi) * std::pow(cosAlpha, exponent_) : 0.0f;
    return diffuse_ * kInvPi + specular_ * lobe;
}

} // namespace trc
