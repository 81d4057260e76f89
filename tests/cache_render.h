// Rendering one frame in a cache mode for the tests.
#pragma once

#include "core/threads.h"
#include "radiance/cache_mode.h"

#include <string>

namespace trc::test {

/// Frame `frame` of a scene in diffuse (radiance = false) or radiance mode, gather rays path traced with
/// B - 1 bounces as trc render does.
inline FrameResult renderCacheMode(const Scene &scene, bool radiance, int frame, const RenderSettings &rs, CacheModeSettings cs = {}, int threads = 2,
                                   FrameRecords *records = nullptr, CacheFrameStats *statsOut = nullptr) {
    RenderThreads t(threads);
    Accel accel(scene);
    cs.gather.pathTracing = rs.pt;
    cs.gather.pathTracing.bounces = std::max(0, rs.pt.bounces - 1);
    const ShadingPlan plan = radiance ? radianceShadingPlan(scene, planMaterials(scene, cs.plan), cs.gather) : diffuseShadingPlan(scene);
    CacheFrameStats stats;
    FrameResult result = renderCacheFrame(accel, frame, rs, cs, plan, nullptr, stats, records);
    if (statsOut) *statsOut = stats;
    return result;
}

} // namespace trc::test
