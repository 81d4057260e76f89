// A Lambertian lobe plus a specular lobe (the shape of trc's phong and ggx):
// eval and pdf come from doEvalPdf, sampling picks one of the selected lobes in
// proportion to the lobes' albedos (the luminances of their colours) and
// completes the sample from the selected lobes.
#pragma once

#include "brdf/lobe_albedo.h"
#include "core/scene/bsdf.h"
#include "core/util/sampling.h"

#include <memory>
#include <mutex>

namespace trc {

class DiffuseSpecularBsdf : public Bsdf {
public:
    DiffuseSpecularBsdf(const Color3f &diffuse, const Color3f &specular)
        : diffuse_(diffuse), specular_(specular), pSpecular_(specularLobeProbability(diffuse, specular)) {}

    Color3f diffuseReflectance() const final { return diffuse_; }
    /// The specular lobe's colour as the material was made with it (trc export writes it back).
    const Color3f &specularReflectance() const { return specular_; }
    bool isGlossy() const final { return (specular_ > 0.0f).any(); }
    /// diffuse + the specular lobe's directional albedo (tabulated on first use; docs/algorithms.md §7.5).
    Color3f directionalAlbedo(const Vector3f &wo) const final {
        // rho(wo) = rho_d + rho_s(wo): the two lobes' albedos add (docs/algorithms.md §7.5).
        if (!isGlossy()) return diffuse_;
        if (sharedAlbedo_) return diffuse_ + specular_ * sharedAlbedo_->at(sharedParameter_, wo.z());
        std::call_once(specularAlbedoOnce_, [this] {
            specularAlbedo_ = std::make_unique<LobeAlbedoTable>([this](const Vector3f &wo, const Point2f &u) {
                const Vector3f wi = sampleSpecular(wo, u);
                if (!bothAbove(wi, wo)) return Color3f(Color3f::Zero());
                float pdf = 0.0f;
                const Color3f f = evalSpecular(wi, wo, pdf);
                return pdf > 0.0f ? Color3f(f * (wi.z() / pdf)) : Color3f(Color3f::Zero());
            });
        });
        return diffuse_ + specularAlbedo_->at(wo.z());
    }

    /// Reads the specular lobe's albedo from `grid` at lobe parameter p (this BSDF's own) instead of tabulating it:
    /// a textured material's per-point BSDFs share one grid (docs/algorithms.md §7.8). `grid` must outlive this BSDF.
    void shareAlbedo(const LobeAlbedoGrid *grid, float p) {
        sharedAlbedo_ = grid;
        sharedParameter_ = p;
    }

protected:
    /// f and sampling density of the specular lobe alone, for wi and wo both above the surface.
    virtual Color3f evalSpecular(const Vector3f &wi, const Vector3f &wo, float &specularPdf) const = 0;
    /// A direction from the specular lobe alone (it may fall below the surface).
    virtual Vector3f sampleSpecular(const Vector3f &wo, const Point2f &u) const = 0;

    Color3f diffuse_, specular_;

private:
    float pSpecular_;
    const LobeAlbedoGrid *sharedAlbedo_ = nullptr;
    float sharedParameter_ = 0.0f;
    /// The specular lobe's directional albedo over cos(theta_o), made by the first directionalAlbedo().
    mutable std::once_flag specularAlbedoOnce_;
    mutable std::unique_ptr<LobeAlbedoTable> specularAlbedo_;

    /// Probabilities of choosing each lobe, renormalized over the selected ones (a lone lobe has 1).
    struct LobeChoice {
        float diffuse, specular;
    };
    LobeChoice lobeChoice(BsdfLobe lobes) const {
        switch (lobes) {
        case BsdfLobe::All: return {1.0f - pSpecular_, pSpecular_};
        case BsdfLobe::Diffuse: return {1.0f, 0.0f};
        case BsdfLobe::Glossy: return {0.0f, 1.0f};
        case BsdfLobe::None: break;
        }
        return {0.0f, 0.0f};
    }

    Color3f doEvalPdf(const Vector3f &wi, const Vector3f &wo, float &pdfOut, BsdfLobe lobes) const final {
        pdfOut = 0.0f;
        if (!bothAbove(wi, wo)) return Color3f::Zero();
        float specularPdf = 0.0f;
        const Color3f specular = hasLobe(lobes, BsdfLobe::Glossy) ? evalSpecular(wi, wo, specularPdf) : Color3f(Color3f::Zero());
        const LobeChoice p = lobeChoice(lobes);
        // One-sample mixture density (Veach 1997, sec. 9.2.4): p_d cos(theta_i)/pi + p_s specularPdf.
        pdfOut = p.diffuse * wi.z() * kInvPi + p.specular * specularPdf;
        return (hasLobe(lobes, BsdfLobe::Diffuse) ? Color3f(diffuse_ * kInvPi) : Color3f(Color3f::Zero())) + specular;
    }
    Color3f doEval(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) const final {
        float unused;
        return doEvalPdf(wi, wo, unused, lobes);
    }
    float doPdf(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) const final {
        float p;
        doEvalPdf(wi, wo, p, lobes);
        return p;
    }
    BsdfSample doSample(const Vector3f &wo, const Point2f &u, float uLobe, BsdfLobe lobes) const final {
        if (wo.z() <= 0.0f) return BsdfSample();
        const Vector3f wi = uLobe >= lobeChoice(lobes).specular ? squareToCosineHemisphere(u) : sampleSpecular(wo, u);
        return finishSample(*this, wi, wo, lobes);
    }
};

} // namespace trc
