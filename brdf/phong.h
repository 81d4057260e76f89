// Energy-normalized modified Phong (Lafortune & Willems 1994; as Mitsuba 0.6's
// "phong"), "type": "phong":
//   f = diffuse/pi + specular * (e+2)/(2 pi) * max(0, cos alpha)^e,
// alpha the angle between wi and the mirror direction of wo.
//
// Parameters:
//   diffuse   [r, g, b] >= 0   default [0.5, 0.5, 0.5]
//   specular  [r, g, b] >= 0   default [0.2, 0.2, 0.2]
//   exponent  e > 0            default 30
// Sampling: the diffuse lobe by cosine, the specular lobe by cos^e(alpha)
// about the mirror direction, chosen in proportion to the lobes' luminances.
#pragma once

#include "brdf/bsdf.h"

namespace trc {

class Phong final : public Bsdf {
public:
    Phong(const Color3f &diffuse, const Color3f &specular, float exponent)
        : diffuse_(diffuse), specular_(specular), exponent_(exponent), pSpecular_(specularLobeProbability(diffuse, specular)) {}
    Color3f eval(const Vector3f &wi, const Vector3f &wo) const override;
    BsdfSample sample(const Vector3f &wo, const Point2f &u, float uLobe) const override;
    float pdf(const Vector3f &wi, const Vector3f &wo) const override;
    Color3f evalPdf(const Vector3f &wi, const Vector3f &wo, float &pdfOut) const override;
    Color3f diffuseReflectance() const override { return diffuse_; }
    bool isGlossy() const override { return (specular_ > 0.0f).any(); }
    float exponent() const { return exponent_; }

private:
    Color3f diffuse_, specular_;
    float exponent_, pSpecular_;
};

} // namespace trc
