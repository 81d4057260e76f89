// Unidirectional path tracing with next-event estimation and multiple
// importance sampling (the `pt` mode, trc's reference; docs/algorithms.md §8).
#pragma once

#include "core/render/shading.h"
#include "core/util/enum_names.h"

#include <vector>

namespace trc {

/// How pt mode traces its camera samples' paths.
enum class PathBatching {
    Single, ///< one path at a time, one ray per Embree call (radianceAt)
    Waves,  ///< a batch of paths a vertex at a time, their rays in packets (radianceBatch, docs/algorithms.md §8.6)
};

/// single, waves.
const EnumNames<PathBatching> &pathBatchingNames();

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
    /// pt mode's paths: in waves by default; one at a time for the tests that compare the two.
    PathBatching batching = PathBatching::Waves;
};

/// The first hit's direct light (its light samples' term) drawn from a stream of its own, and its value: what a
/// cache's gather keeps of each stratum so that a moving light's effect on the hit can be re-shaded later with the
/// same light samples (docs/algorithms.md §1.9).
struct FirstDirect {
    PCG32 rng;
    Color3f value = Color3f::Zero();
};

/// Samples shaded together (a tile's camera samples, a record's gather strata): each one's first hit (its shading
/// point where found is 1), its generator (drawn up to its ray) and its pixel; firsts, when not empty, holds each
/// sample's FirstDirect (radianceAt's `first`).
struct SampleBatch {
    std::vector<ShadingPoint> points;
    std::vector<PCG32> rngs;
    std::vector<uint64_t> pixels;
    std::vector<uint8_t> found;
    std::vector<FirstDirect> firsts;
    size_t size() const { return points.size(); }
    void clear() {
        points.clear();
        rngs.clear();
        pixels.clear();
        found.clear();
        firsts.clear();
    }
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

/// radianceAt(..., countEmission, ..., first) of every sample of the batch with a first hit (L[i] = 0 for the others;
/// first the sample's batch.firsts entry, or none where firsts is empty), the batch's paths traced together a vertex at
/// a time with their rays in packets (docs/algorithms.md §8.6). Each sample draws from its own generators the numbers
/// radianceAt would, so the two agree but for the rounding of Embree's packet and single-ray kernels. The batch's
/// points become the paths' later vertices.
void radianceBatch(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, bool countEmission, SampleBatch &batch, Color3f *L,
                   RayCounters &rays);

/// radianceAt the shading point of `hit`, seen along ray.
inline Color3f radianceFromHit(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, const Ray &ray, const Hit &hit,
                               bool countEmission, PCG32 &rng, RayCounters &rays, FirstDirect *first = nullptr) {
    return radianceAt(accel, emitters, settings, makeShadingPoint(accel.scene(), hit, -ray.d), countEmission, rng, rays, first);
}

} // namespace trc
