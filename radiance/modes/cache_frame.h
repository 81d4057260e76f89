// One frame of trc's cache modes: irradiance caching (diffuse mode) and
// radiance caching (radiance mode) at the camera hits. What a frame shares (its
// settings, statistics, caches and context), and the frame itself: records
// placed where the image lacks coverage (radiance/modes/placement.h), then the
// shading pass (radiance/modes/shading.h).
#pragma once

#include "core/render/emitters.h"
#include "core/render/renderer.h"
#include "core/scene/camera.h"
#include "radiance/cache/cache_lookups.h"
#include "radiance/irradiance/irradiance_cache.h"
#include "radiance/irradiance/irradiance_gather.h"
#include "radiance/glossy/radiance_cache.h"
#include "radiance/glossy/radiance_gather.h"
#include "radiance/plan/shading_plan.h"

namespace trc {

/// How often the shading pass interpolates the caches (--lookups).
enum class LookupRate {
    PerPixel,  ///< once per pixel and surface: the pixel's other samples on that surface reuse the interpolated term
    PerSample, ///< at every sample's hit
};

/// per-pixel (PerPixel), per-sample.
const EnumNames<LookupRate> &lookupRateNames();

struct CacheModeSettings {
    CacheSettings cache;          ///< irradiance records
    CacheSettings radianceCache;  ///< radiance records (the same defaults)
    GatherSettings gather;
    PlanSettings plan;            ///< radiance mode: which materials get which records
    int overtureSpacing = 32;     ///< pixel spacing of the first placement pass, halved each pass down to 1. Default 32.
    LookupRate lookups = LookupRate::PerPixel; ///< default per-pixel
};

/// The area-light samples per shading point `--light-samples auto` gives the cache modes, at camera hits and on
/// the gathers' paths alike: round(4 / a) within [1, 16] for record accuracy a (docs/algorithms.md §6.5).
int cacheLightSamples(float accuracy);

/// What the cache modes count while shading.
struct LookupCounters {
    CacheLookups irradiance, radiance;
    ShRotationCounters rotation;     ///< of interpolated radiance into shading frames
    /// Camera-ray samples by shading path: irradiance records, radiance records, glossy term sampled.
    uint64_t samplesIrradiance = 0, samplesRadiance = 0, samplesSampled = 0;
    uint64_t reused = 0;             ///< samples that reused their pixel's interpolated term (--lookups per-pixel)
    LookupCounters &operator+=(const LookupCounters &o) {
        irradiance += o.irradiance;
        radiance += o.radiance;
        rotation += o.rotation;
        samplesIrradiance += o.samplesIrradiance;
        samplesRadiance += o.samplesRadiance;
        samplesSampled += o.samplesSampled;
        reused += o.reused;
        return *this;
    }

    /// Checkpoints (core/util/binary_io.h): every field above, in order.
    void write(BinaryWriter &w) const;
    static LookupCounters read(BinaryReader &in);
};

struct CacheFrameStats {
    uint64_t recordsCreated = 0;          ///< irradiance records
    uint64_t radianceRecordsCreated = 0;
    uint64_t candidatesComputed = 0;      ///< records gathered (both kinds), including those a pass then found redundant
    uint64_t rejectedRecords = 0;         ///< records gathered with a non-finite value, not inserted (placement and replacements)
    LookupCounters lookups;               ///< of the shading pass (fallbacks: samples path traced instead)
    RadianceRecordTimes radianceTimes;    ///< thread-seconds in SH projection and gradients of radiance records
    uint64_t pixels = 0;
    double secondsRecords = 0.0, secondsShading = 0.0;             ///< wall-clock time of the placement passes and of the shading pass
    double embreeSecondsRecords = 0.0, embreeSecondsShading = 0.0; ///< thread-seconds inside Embree in those (0 unless RayTiming is on)
    RayCounters recordRays;               ///< rays traced for records (part of the frame's rays)

    /// Checkpoints (core/util/binary_io.h): every field above, in order.
    void write(BinaryWriter &w) const;
    static CacheFrameStats read(BinaryReader &in);
};

/// The records a frame made, for debug pictures and tests.
struct FrameRecords {
    std::vector<IrradianceRecord> irradiance;
    std::vector<RadianceRecord> radiance;
};

/// The caches of one frame.
struct FrameCaches {
    IrradianceCache irradiance;
    RadianceCache radiance;
    FrameCaches(const Eigen::AlignedBox3f &bounds, const CacheModeSettings &cs) : irradiance(bounds, cs.cache), radiance(bounds, cs.radianceCache) {}
};

/// One frame of a cache mode: the scene at that frame (accel moved there), its lights and camera, and the
/// settings and plan every step of the frame follows.
struct FrameContext {
    const Accel &accel;
    const Emitters &emitters;
    const Camera &camera;
    int frame;
    const RenderSettings &rs;
    const CacheModeSettings &cs;
    const ShadingPlan &plan;
    /// What the frame's record gathers see.
    GatherContext gather() const { return {accel, emitters, cs.gather}; }
};

/// Renders one frame in a cache mode following `plan` (diffuseShadingPlan or radianceShadingPlan).
FrameResult renderCacheFrame(Accel &accel, int frame, const RenderSettings &rs, const CacheModeSettings &cs, const ShadingPlan &plan,
                             ProgressReporter *progress, CacheFrameStats &stats, FrameRecords *recordsOut = nullptr);

} // namespace trc
