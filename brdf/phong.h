// Energy-normalized modified Phong (Lafortune & Willems 1994; as Mitsuba 0.6's
// "phong"), "type": "phong":
//   f = diffuse/pi + specular * (e+2)/(2 pi) * max(0, cos alpha)^e,
// alpha the angle between wi and the mirror direction of wo.
//
// Parameters:
//   diffuse   [r, g, b] >= 0   default [0.5, 0.5, 0.5]
//   specular  [r, g, b] >= 0   default [0.2, 0.2, 0.2]
//   exponent  e > 0            default 30
#pragma once

#include "brdf/bsdf.h"

namespace trc {

class Phong final : public Bsdf {
public:
    Phong(const Color3f &diffuse, const Color3f &specular, float exponent)
        : diffuse_(diffuse), specular_(specular), exponent_(exponent) {}
    Color3f eval(const Vector3f &wi, const Vector3f &wo) const override;
    bool isGlossy() const override { return (specular_ > 0.0f).any(); }

private:
    Color3f diffuse_, specular_;
    float exponent_;
};

} // namespace trc
