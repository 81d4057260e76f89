// The BSDF interface. Queries are in the local shading frame, z = normal
// (Nori's convention): wi points toward the light, wo toward the viewer, both
// unit length. Every reflecting material is two-sided: the integrator flips
// the frame to the side of wo before it asks.
//
// Lobe selection (after pbrt-v4's BxDFReflTransFlags and Mitsuba 3's
// BSDFContext): every query takes a BsdfLobe mask, All by default. A query with
// a mask answers for the BSDF made of the selected lobes alone: eval() is their
// f, sample() draws only from them (the lobe choice renormalized over the
// selected lobes) with weight f_selected cos / pdf_selected, and pdf() is the
// density sample() has with that mask. With All every answer is the whole
// BSDF's, computed with the same float operations as a query without a mask.
//
// The public queries are non-virtual and hold the default mask; BSDFs override
// the protected do*() functions (the non-virtual interface idiom), so no
// override can carry a default of its own.
#pragma once

#include "core/util/math.h"

#include <cstdint>

namespace trc {

/// A set of lobes: the Lambertian term (Diffuse) and the view-dependent specular term (Glossy).
enum class BsdfLobe : uint8_t { None = 0, Diffuse = 1, Glossy = 2, All = 3 };

constexpr BsdfLobe operator|(BsdfLobe a, BsdfLobe b) { return BsdfLobe(uint8_t(a) | uint8_t(b)); }
constexpr BsdfLobe operator&(BsdfLobe a, BsdfLobe b) { return BsdfLobe(uint8_t(a) & uint8_t(b)); }
/// True when `mask` selects `lobe`.
constexpr bool hasLobe(BsdfLobe mask, BsdfLobe lobe) { return (mask & lobe) != BsdfLobe::None; }

/// The result of importance sampling a BSDF for a given wo.
struct BsdfSample {
    Vector3f wi = Vector3f::UnitZ();
    Color3f weight = Color3f::Zero(); ///< f(wi, wo) cos(theta_i) / pdf, zero when the sample failed
    float pdf = 0.0f;                 ///< solid-angle density of wi, as pdf(wi, wo)
    bool valid() const { return pdf > 0.0f && (weight > 0.0f).any(); }
};

class Bsdf {
public:
    virtual ~Bsdf() = default;
    /// f(wi, wo) of the selected lobes, without the cosine; zero when wi or wo is below the surface.
    Color3f eval(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes = BsdfLobe::All) const { return doEval(wi, wo, lobes); }
    /// Samples wi for wo from the selected lobes: a lobe is chosen with probability
    /// proportional to its albedo among the selected ones (uLobe), then a direction from it (u).
    BsdfSample sample(const Vector3f &wo, const Point2f &u, float uLobe, BsdfLobe lobes = BsdfLobe::All) const {
        return doSample(wo, u, uLobe, lobes);
    }
    /// Solid-angle density with which sample() with the same mask returns wi for wo.
    float pdf(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes = BsdfLobe::All) const { return doPdf(wi, wo, lobes); }
    /// eval() and pdf() together (BSDFs override doEvalPdf to share their work).
    Color3f evalPdf(const Vector3f &wi, const Vector3f &wo, float &pdfOut, BsdfLobe lobes = BsdfLobe::All) const {
        return doEvalPdf(wi, wo, pdfOut, lobes);
    }
    /// True when the reflection depends on the view direction (a specular lobe).
    virtual bool isGlossy() const = 0;
    /// Albedo of the Lambertian term (f contains diffuseReflectance / pi).
    virtual Color3f diffuseReflectance() const = 0;
    /// Directional albedo rho(wo) = integral of f(wi, wo) cos(theta_i) over the hemisphere: the fraction of light
    /// from every direction reflected toward wo (docs/algorithms.md §7.5). wo at or below the surface counts as grazing.
    virtual Color3f directionalAlbedo(const Vector3f &wo) const = 0;

protected:
    virtual Color3f doEval(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) const = 0;
    virtual BsdfSample doSample(const Vector3f &wo, const Point2f &u, float uLobe, BsdfLobe lobes) const = 0;
    virtual float doPdf(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) const = 0;
    virtual Color3f doEvalPdf(const Vector3f &wi, const Vector3f &wo, float &pdfOut, BsdfLobe lobes) const {
        pdfOut = doPdf(wi, wo, lobes);
        return doEval(wi, wo, lobes);
    }
};

/// True when both directions are strictly above the local surface.
inline bool bothAbove(const Vector3f &wi, const Vector3f &wo) { return wi.z() > 0.0f && wo.z() > 0.0f; }

/// Probability of choosing the specular lobe of a diffuse + specular BSDF:
/// the lobes' albedos are taken as the luminances of their colours.
inline float specularLobeProbability(const Color3f &diffuse, const Color3f &specular) {
    const float d = luminance(diffuse), s = luminance(specular);
    return d + s > 0.0f ? s / (d + s) : 0.0f;
}

/// Completes a sample from a chosen direction: pdf and weight from the selected lobes of the BSDF.
inline BsdfSample finishSample(const Bsdf &bsdf, const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) {
    BsdfSample s;
    if (!bothAbove(wi, wo)) return s;
    s.wi = wi;
    const Color3f f = bsdf.evalPdf(wi, wo, s.pdf, lobes);
    if (s.pdf > 0.0f) s.weight = f * (wi.z() / s.pdf);
    return s;
}

} // namespace trc
