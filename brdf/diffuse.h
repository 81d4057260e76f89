// Lambertian reflection, "type": "diffuse".
//
// Parameters:
//   albedo  [r, g, b] in [0, 1]  default [0.5, 0.5, 0.5]   f = albedo / pi
// Sampling: cosine-weighted hemisphere. One lobe, BsdfLobe::Diffuse: a mask
// without it (Glossy) gives f = 0, pdf = 0 and no valid sample.
#pragma once

#include "core/scene/bsdf.h"

namespace trc {

class Diffuse final : public Bsdf {
public:
    explicit Diffuse(const Color3f &albedo) : albedo_(albedo) {}
    Color3f diffuseReflectance() const override { return albedo_; }
    /// The albedo, for every wo (docs/algorithms.md §7.5).
    Color3f directionalAlbedo(const Vector3f &) const override { return albedo_; }
    bool isGlossy() const override { return false; }
    const Color3f &albedo() const { return albedo_; }

private:
    Color3f doEval(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) const override;
    BsdfSample doSample(const Vector3f &wo, const Point2f &u, float uLobe, BsdfLobe lobes) const override;
    float doPdf(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) const override;
    /// Both at once, one virtual call (the base class default makes three) per light or BSDF sample.
    Color3f doEvalPdf(const Vector3f &wi, const Vector3f &wo, float &pdfOut, BsdfLobe lobes) const override;
    /// True when the mask selects the lobe and both directions are above the surface.
    static bool reflects(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) { return hasLobe(lobes, BsdfLobe::Diffuse) && bothAbove(wi, wo); }

    Color3f albedo_;
};

} // namespace trc
