// Rendering one frame in a cache mode for the tests.
#pragma once

#include "core/util/threads.h"
#include "radiance/modes/cache_frame.h"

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

#include "radiance/plan/effects.h"
#include "radiance/temporal/sequence.h"

namespace trc::test {

/// One frame of a temporal sequence as the tests see it.
struct SequenceFrame {
    Image image;
    uint64_t invalidSamples = 0; ///< NaN or Inf pixel samples (FrameResult::invalidSamples)
    TemporalFrameStats stats;
    std::vector<RecordLife> lives;
};

/// Frames first..last in a cache mode with record reuse by `mode` (Auto: as trc render plans it).
inline std::vector<SequenceFrame> renderTemporal(const Scene &scene, bool radiance, int first, int last, const RenderSettings &rs, TemporalMode mode,
                                                int threads = 2, TemporalSettings ts = {}) {
    RenderThreads t(threads);
    Accel accel(scene);
    CacheModeSettings cs;
    cs.gather.pathTracing = rs.pt;
    cs.gather.pathTracing.bounces = std::max(0, rs.pt.bounces - 1);
    const ShadingPlan plan = radiance ? radianceShadingPlan(scene, planMaterials(scene, cs.plan), cs.gather) : diffuseShadingPlan(scene);
    const Effects e = analyzeEffects(scene);
    const TemporalPlan tp = planTemporal(mode, e.lightingChanges(), last - first + 1);
    ts.mode = mode;
    TemporalJob job{first, last, rs, cs, ts, tp.mode, tp.neverExpire, e.lightsMove(), true};
    std::vector<SequenceFrame> out;
    renderTemporalSequence(accel, plan, job, [&](int, const FrameResult &r, const TemporalFrameStats &s, const std::vector<RecordLife> &l) {
        out.push_back({r.image, r.invalidSamples, s, l});
    });
    return out;
}

} // namespace trc::test
