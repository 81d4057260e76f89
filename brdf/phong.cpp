#include "brdf/phong.h"

#include "core/frame.h"
#include "core/sampling.h"

namespace trc {

static Vector3f mirror(const Vector3f &wo) { return Vector3f(-wo.x(), -wo.y(), wo.z()); }

/// cos^e(alpha) for cos(alpha) = c, computed in log space so e up to 1e5 stays exact.
static float cosPower(float c, float e) { return c > 0.0f ? std::exp(e * std::log(c)) : 0.0f; }

Color3f Phong::eval(const Vector3f &wi, const Vector3f &wo) const {
    if (!bothAbove(wi, wo)) return Color3f::Zero();
    // Lafortune & Willems 1994, normalized modified Phong: (e+2)/(2 pi) cos^e(alpha).
    const float lobe = (exponent_ + 2.0f) * (0.5f * kInvPi) * cosPower(wi.dot(mirror(wo)), exponent_);
    return diffuse_ * kInvPi + specular_ * lobe;
}

BsdfSample Phong::sample(const Vector3f &wo, const Point2f &u, float uLobe) const {
    if (wo.z() <= 0.0f) return BsdfSample();
    if (uLobe >= pSpecular_) return finishSample(*this, squareToCosineHemisphere(u), wo);
    // cos(alpha) = u^(1/(e+1)) has density (e+1)/(2 pi) cos^e(alpha) about the mirror direction.
    const float cosA = std::exp(std::log(std::max(u.x(), 1e-30f)) / (exponent_ + 1.0f));
    const float sinA = safeSqrt(1.0f - cosA * cosA), phi = 2.0f * kPi * u.y();
    const Frame lobe(mirror(wo));
    return finishSample(*this, lobe.toWorld(Vector3f(sinA * std::cos(phi), sinA * std::sin(phi), cosA)).normalized(), wo);
}

float Phong::pdf(const Vector3f &wi, const Vector3f &wo) const {
    if (!bothAbove(wi, wo)) return 0.0f;
    const float spec = (exponent_ + 1.0f) * (0.5f * kInvPi) * cosPower(wi.dot(mirror(wo)), exponent_);
    return (1.0f - pSpecular_) * squareToCosineHemispherePdf(wi) + pSpecular_ * spec;
}

} // namespace trc
