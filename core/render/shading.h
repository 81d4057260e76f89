// A surface point prepared for shading, and next-event estimation of direct
// light (area emitters, point and spot lights) at it.
#pragma once

#include "core/render/accel.h"
#include "core/render/emitters.h"
#include "core/util/frame.h"
#include "core/util/rng.h"
#include "core/util/stats.h"

#include <vector>

namespace trc {

struct ShadingPoint {
    Hit hit;
    Frame frame;              ///< shading frame, n on the side of wo (two-sided materials)
    Normal3f ng;              ///< geometric normal on the side of wo
    Vector3f wo;              ///< toward the viewer, world space
    Vector3f woLocal;         ///< wo in the shading frame (the BSDF queries' wo)
    const Material *material = nullptr;
    PointBsdf bsdf;           ///< the material's BSDF at this point (its textures' values here); null for emitters
    size_t materialIndex = 0; ///< of material in Scene::materials

    /// Offset origin for a ray leaving toward world direction d.
    Point3f spawnOrigin(const Vector3f &d, float sceneScale) const {
        return offsetRayOrigin(hit.p, d.dot(ng) >= 0.0f ? ng : Normal3f(-ng), sceneScale);
    }
    /// f(wi, wo) cos(theta_i) for world direction wi; zero when wi leaves below
    /// the geometric surface (no light through the surface via shading normals).
    Color3f bsdfCos(const Vector3f &wi) const;
    /// The same, with the BSDF's solid-angle density of sampling wi.
    Color3f bsdfCosPdf(const Vector3f &wi, float &pdf) const;
};

/// Orients the hit's normals toward wo (the negated ray direction).
ShadingPoint makeShadingPoint(const Scene &scene, const Hit &hit, const Vector3f &wo);

/// Emitted radiance toward wo of an emitter hit (front side only), else zero.
Color3f emitted(const ShadingPoint &sp);

/// Power heuristic with beta = 2 (Veach 1997, eq. 9.13) for one sample of each strategy (docs/algorithms.md §8.3).
inline float powerHeuristic(float pdfA, float pdfB) {
    const float a = pdfA * pdfA, b = pdfB * pdfB;
    return a + b > 0.0f ? a / (a + b) : 0.0f;
}

/// Solid-angle density of an area-emitter sample at distance^2 dist2 whose
/// emitting normal makes cosine cosLight with the direction toward the shading point.
inline float areaToSolidAngle(float pdfArea, float dist2, float cosLight) { return cosLight > 0.0f ? pdfArea * dist2 / cosLight : 0.0f; }

/// Reflected direct light at a non-emitter point: lightSamples samples of the
/// area emitters (chosen by area x luminance), weighted by the power heuristic
/// against one BSDF sample when `mis`, plus every point and spot light (a spot's
/// through its falloff, docs/algorithms.md §8.5, none where that is 0); a shadow ray each.
Color3f directLight(const Accel &accel, const Emitters &emitters, const ShadingPoint &sp, bool mis, int lightSamples, PCG32 &rng, RayCounters &rays);

/// One light sample of directLight before its shadow ray: what it adds when `shadow` is unblocked.
struct LightCandidate {
    Color3f value;
    Ray shadow;
};

/// Appends directLight's light samples at sp that can add anything, in the order directLight sums them, drawing the
/// same numbers from rng: directLight is the sum of the values whose shadow rays are unblocked. The batched path
/// tracer traces the shadow rays of many points together (docs/algorithms.md §8.6).
void directLightCandidates(const Accel &accel, const Emitters &emitters, const ShadingPoint &sp, bool mis, int lightSamples, PCG32 &rng,
                           std::vector<LightCandidate> &out);

} // namespace trc
