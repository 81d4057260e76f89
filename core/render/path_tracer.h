// Unidirectional path tracing with next-event estimation and multiple
// importance sampling (the `pt` mode, trc's reference; docs/algorithms.md §8).
#pragma once

#include "core/render/shading.h"

namespace trc {

struct PathTracerSettings {
    /// Indirect bounces: 0 = direct light only (Mitsuba max_depth = bounces + 2). Default 3.
    int bounces = 3;
    /// Russian roulette from this bounce on (1 = from the first indirect bounce). Default 5.
    int rrDepth = 5;
    /// Combine light sampling and BSDF sampling of area emitters by the power
    /// heuristic (true), or use light sampling alone (false). Default true.
    bool mis = true;
    /// Area-light samples (shadow rays) per path vertex. Default 1.
    int lightSamples = 1;
};

/// The first hit's direct light (its light samples' term) drawn from a stream of its own, and its value: what a
/// cache's gather keeps of each stratum so that a moving light's effect on the hit can be re-shaded later with the
/// same light samples (docs/algorithms.md §1.9).
struct FirstDirect {
    PCG32 rng;
    Color3f value = Color3f::Zero();
};

/// Radiance leaving the shading point sp toward sp's wo, by path tracing from it.
/// countEmission: add the point's own emission (camera rays) or not (gather rays
/// of the caches, whose direct light is computed per pixel).
/// first, when given, draws the first vertex's light samples from first->rng and receives their term in first->value.
/// Every vertex gets direct light by next-event estimation (MIS-weighted against the BSDF sample that continues the
/// path) and the path goes on along a direction importance-sampled from its BSDF. pt mode calls it at each camera
/// ray's first hit with countEmission (core/render/renderer.h finds that hit and its shading point).
Color3f radianceAt(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, const ShadingPoint &sp, bool countEmission,
                   PCG32 &rng, RayCounters &rays, FirstDirect *first = nullptr);

/// radianceAt the shading point of `hit`, seen along ray.
inline Color3f radianceFromHit(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, const Ray &ray, const Hit &hit,
                               bool countEmission, PCG32 &rng, RayCounters &rays, FirstDirect *first = nullptr) {
    return radianceAt(accel, emitters, settings, makeShadingPoint(accel.scene(), hit, -ray.d), countEmission, rng, rays, first);
}

} // namespace trc
