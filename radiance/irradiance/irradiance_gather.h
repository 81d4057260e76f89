// Computing one irradiance record: gather a stratified hemisphere at a point,
// estimate E, distances and gradients, and set the validity radius with its
// clamps (screen-space, scene size, gradient limiting).
#pragma once

#include "core/render/path_tracer.h"
#include "radiance/cache/hemisphere.h"
#include "radiance/irradiance/irradiance_record.h"

namespace trc {

struct RecordPlacement {
    Point3f p;
    Normal3f n;        ///< shading normal on the viewer's side: the record's hemisphere
    Normal3f ng;       ///< geometric normal on the same side (ray offsets, horizon)
    float footprint;   ///< side of one pixel's projection onto the surface at p
    uint32_t object = 0; ///< the object p lies on (temporal records move with it)

    /// Checkpoints (core/util/binary_io.h): p, n, ng, footprint, object; read refuses an object not below `objects`.
    void write(BinaryWriter &w) const;
    static RecordPlacement read(BinaryReader &in, size_t objects);
};

struct GatherSettings {
    int hemisphere = 12;       ///< M theta divisions; N = round(pi M) phi divisions. Default 12 (456 rays).
    float minSpacing = 3.0f;   ///< R_min in pixel footprints (Mitsuba's 3). Default 3.
    float maxSpacing = 20.0f;  ///< R_max in pixel footprints (Mitsuba's 20). Default 20.
    /// Path tracing of each gather ray's hit: bounces = B - 1 for `--bounces B`.
    PathTracerSettings pathTracing;
};

/// What a record's gather sees: the scene at one frame (accel moved there), its lights, and the settings.
struct GatherContext {
    const Accel &accel;
    const Emitters &emitters;
    const GatherSettings &settings;
};

struct GatherTrace;

/// Traces one jittered ray per stratum of h (its kind and size set) in `frame` at `at`: each
/// stratum's radiance is the light leaving the hit toward p by path tracing (emission excluded:
/// direct light is per pixel), its distance the hit's (at least one footprint; infinity on a miss).
/// Each stratum's path draws from streams of its own (stratumRng), keyed by two numbers of rng.
/// trace, when given, receives every stratum's hit (t = infinity where the ray missed or went below the surface), its
/// direct light and the key; its strata are the caller's to set.
void gatherStrata(const GatherContext &g, const RecordPlacement &at, const Frame &frame, HemisphereStrata &h, PCG32 &rng, RayCounters &rays,
                  GatherTrace *trace = nullptr);

/// A record's gather, kept to follow the record over time: its strata and their hits.
struct GatherTrace {
    HemisphereStrata strata{0, 0};
    std::vector<Hit> hits;       ///< per stratum; t = infinity where the ray missed or went below the surface
    std::vector<Color3f> direct; ///< per stratum: the hit's direct light (its light samples' term) within its radiance
    /// Per stratum: the hit's direct light when the stratum was last traced (its indirect light is from then; a later
    /// frame re-shades only the direct light, docs/algorithms.md §1.9).
    std::vector<Color3f> directTraced;
    uint64_t key = 0;            ///< the gather's key: stratum i's random streams are stratumRng(key, i, ...)

    /// Checkpoints (core/util/binary_io.h): layout, directions, radiance, distances, hits, direct light, key; read
    /// refuses a layout of another size than its vectors and hits on objects not below `objects`.
    void write(BinaryWriter &w) const;
    static GatherTrace read(BinaryReader &in, size_t objects);
};

/// A gather hit in checkpoints (core/util/binary_io.h): t, p, ng, ns, object, prim; read refuses a hit on an object
/// not below `objects`.
void writeHit(BinaryWriter &w, const Hit &h);
Hit readHit(BinaryReader &in, size_t objects);

/// The random streams of stratum i of a gather with key `key`: the path from its hit (StratumStream::Path) and that
/// hit's light samples (StratumStream::Direct). A stratum traced again, or its hit re-shaded, at a later frame draws
/// the same numbers as the gather did (docs/algorithms.md §1.9).
enum class StratumStream : uint32_t { Path = 0, Direct = 1 };
PCG32 stratumRng(uint64_t key, size_t i, StratumStream stream);

/// What a gather gets from one stratum's ray: the radiance leaving its hit toward the record (emission excluded), its
/// distance (at least one footprint; infinity on a miss or below the surface), the hit, and the hit's direct light.
struct StratumSample {
    Color3f radiance = Color3f::Zero();
    float distance = std::numeric_limits<float>::infinity();
    Hit hit{std::numeric_limits<float>::infinity()};
    Color3f direct = Color3f::Zero();
};

/// Stratum i's ray from `origin` along the world direction d at `at`, drawing from the streams stratumRng(key, i, ...).
StratumSample traceStratum(const GatherContext &g, const RecordPlacement &at, const Point3f &origin, const Vector3f &d, uint64_t key, size_t i, RayCounters &rays);

/// One stratum to trace: its index (which names its streams) and its world direction.
struct StratumRay {
    size_t index;
    Vector3f d;
};

/// traceStratum of each of `strata`, in order. With the gather's PathBatching::Waves (the default) their paths are
/// traced together in waves with their rays in packets (docs/algorithms.md §8.6), which agrees with traceStratum but
/// for the rounding of Embree's packet kernels; with Single, one at a time by traceStratum.
std::vector<StratumSample> traceStrata(const GatherContext &g, const RecordPlacement &at, const Point3f &origin, const std::vector<StratumRay> &strata,
                                       uint64_t key, RayCounters &rays);

/// The record at `at`. Each gather ray's radiance is the light leaving its hit
/// toward p by path tracing (emission excluded: direct light is per pixel).
IrradianceRecord computeIrradianceRecord(const GatherContext &g, const RecordPlacement &at, PCG32 &rng, RayCounters &rays, GatherTrace *trace = nullptr);

/// The irradiance record of cosine-weighted strata already gathered (radius rules included).
IrradianceRecord irradianceRecordFromStrata(const HemisphereStrata &h, const Frame &frame, const RecordPlacement &at, const GatherSettings &settings,
                                            float sceneExtent);

/// The radius rules applied to a record whose distances are set, given its irradiance E and the norms
/// of E's translational gradient per channel: R = min(minHitDistance/2, scene cap), gradient limiting
/// R <= E_c/|grad_t E_c| (Krivanek et al. 2005), clamp to [rMin, rMax]. Returns the factor by which the
/// caller damps the translational gradients: R_unclamped/rMin when R was clamped up, else 1.
float setRecordRadius(RecordSupport &r, const Color3f &E, const Color3f &gradientNorm, float footprint, const GatherSettings &settings, float sceneExtent);

/// The longest side of the scene's bounds (1 for an empty scene): the unit of the radius caps.
float sceneExtent(const Accel &accel);

} // namespace trc
