// trc's diffuse mode: irradiance caching at the camera hits. Records are
// placed before shading in coarse-to-fine passes over the image (an overture),
// computed in parallel and inserted in a fixed order, so the image does not
// depend on the thread count; then every pixel sample gets direct light as in
// pt plus diffuse-albedo/pi x the interpolated indirect irradiance. The glossy
// part of indirect light is missing by design (radiance mode adds it).
#pragma once

#include "core/renderer.h"
#include "radiance/irradiance_cache.h"
#include "radiance/irradiance_gather.h"

namespace trc {

struct DiffuseModeSettings {
    CacheSettings cache;
    GatherSettings gather;
    int overtureSpacing = 32; ///< pixel spacing of the first placement pass, halved each pass down to 1. Default 32.
};

struct CacheFrameStats {
    uint64_t recordsCreated = 0;
    uint64_t candidatesComputed = 0;   ///< records gathered, including those a pass then found redundant
    LookupCounters lookups;            ///< of the shading pass (fallbacks: samples path traced instead)
    uint64_t pixels = 0;
    double secondsRecords = 0.0, secondsShading = 0.0;
    RayCounters recordRays;            ///< rays traced for records (part of the frame's rays)
};

/// Renders one frame in diffuse mode; `cache` receives the records (for debug pictures and tests).
FrameResult renderDiffuseFrame(Accel &accel, int frame, const RenderSettings &rs, const DiffuseModeSettings &ds, ProgressReporter *progress,
                               CacheFrameStats &stats, std::vector<IrradianceRecord> *recordsOut = nullptr);

} // namespace trc
