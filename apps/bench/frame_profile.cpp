#include "apps/bench/frame_profile.h"

#include "radiance/plan/effects.h"
#include "radiance/temporal/sequence.h"
#include "core/util/timer.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace trc {

namespace {

/// Adds one frame's result and cache-mode counters to the profile.
void addFrame(FrameProfile &p, const FrameResult &result, const CacheFrameStats &stats) {
    ++p.frames;
    p.rays += result.rays;
    p.lookups += stats.lookups;
    p.shProjectionSeconds += stats.radianceTimes.projection;
    p.shGradientSeconds += stats.radianceTimes.gradients;
    p.recordsSeconds += stats.secondsRecords;
    p.shadingSeconds += stats.secondsShading;
    p.recordsEmbreeSeconds += stats.embreeSecondsRecords;
    p.shadingEmbreeSeconds += stats.embreeSecondsShading;
}

/// The parts per frame.
std::vector<TimePart> perFrame(std::vector<TimePart> parts, const FrameProfile &p) {
    for (TimePart &part : parts) part.threadSeconds /= double(std::max(1, p.frames));
    return parts;
}

/// The job's frames in its cache mode, as trc render renders them (without writing images).
void renderFrames(Accel &accel, const ShadingPlan &plan, const RenderJob &job, bool lightsMove, FrameProfile &p) {
    if (p.temporal.mode == TemporalMode::Off) {
        for (int f = job.firstFrame; f <= job.lastFrame; ++f) {
            CacheFrameStats stats;
            const Timer t;
            const FrameResult result = renderCacheFrame(accel, f, job.render, job.cache, plan, nullptr, stats);
            p.frameSeconds.push_back(t.seconds());
            addFrame(p, result, stats);
        }
        return;
    }
    const TemporalJob tj{job.firstFrame, job.lastFrame, job.render, job.cache, job.temporal, p.temporal.mode, p.temporal.neverExpire, lightsMove, true};
    renderTemporalSequence(accel, plan, tj, [&](int, const FrameResult &result, const TemporalFrameStats &ts, const std::vector<RecordLife> &) {
        addFrame(p, result, ts.cache);
        p.frameSeconds.push_back(ts.secondsFrame);
        p.estimateSeconds += ts.secondsEstimate;
        p.estimateEmbreeSeconds += ts.embreeSecondsEstimate;
        p.followSeconds += ts.secondsFollow;
        p.followEmbreeSeconds += ts.embreeSecondsFollow;
    });
}

} // namespace

double FrameProfile::secondsAfterFirstFrame() const {
    if (frameSeconds.size() < 2) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0.0;
    for (size_t f = 1; f < frameSeconds.size(); ++f) sum += frameSeconds[f];
    return sum / double(frameSeconds.size() - 1);
}

double directLightFrameSeconds(Accel &accel, const RenderJob &job) {
    RenderSettings direct = job.render;
    direct.pt.bounces = 0;
    const Timer t;
    for (int f = job.firstFrame; f <= job.lastFrame; ++f) renderFrame(accel, f, direct, nullptr);
    return t.seconds() / double(job.lastFrame - job.firstFrame + 1);
}

std::vector<TimePart> timeBreakdown(const FrameProfile &p) {
    const LookupCounters &l = p.lookups;
    const double threads = double(p.threads);
    const double records = p.recordsSeconds * threads, estimate = p.estimateSeconds * threads, shading = p.shadingSeconds * threads,
                 follow = p.followSeconds * threads;
    const double embreeElsewhere = p.embree.seconds - p.recordsEmbreeSeconds - p.estimateEmbreeSeconds - p.shadingEmbreeSeconds - p.followEmbreeSeconds;
    return perFrame({{"Embree queries", p.embree.seconds},
                     {"SH rotation", l.rotation.seconds},
                     {"SH projection", p.shProjectionSeconds},
                     {"SH gradients", p.shGradientSeconds},
                     {"radiance lookups", l.radiance.seconds - l.rotation.seconds},
                     {"irradiance lookups", l.irradiance.seconds},
                     {"reprojection estimate", estimate - p.estimateEmbreeSeconds},
                     {"ends of lives (updates, replacements)", follow - p.followEmbreeSeconds},
                     {"placement, other", records - p.recordsEmbreeSeconds - p.shProjectionSeconds - p.shGradientSeconds},
                     {"shading, other", shading - p.shadingEmbreeSeconds - l.radiance.seconds - l.irradiance.seconds},
                     {"rest of the frame", p.threadSeconds() - records - estimate - follow - shading - embreeElsewhere}},
                    p);
}

std::vector<TimePart> embreeByPhase(const FrameProfile &p) {
    return perFrame({{"in placement", p.recordsEmbreeSeconds},
                     {"in estimate", p.estimateEmbreeSeconds},
                     {"in ends of lives", p.followEmbreeSeconds},
                     {"in shading", p.shadingEmbreeSeconds},
                     {"in the rest", p.embree.seconds - p.recordsEmbreeSeconds - p.estimateEmbreeSeconds - p.followEmbreeSeconds - p.shadingEmbreeSeconds}},
                    p);
}

FrameProfile profileFrames(Accel &accel, const RenderJob &job, int threads) {
    const Scene &scene = accel.scene();
    const Effects effects = analyzeEffects(scene);
    const ShadingPlan plan = shadingPlanFor(job.mode, scene, job.cache);
    FrameProfile p;
    p.temporal = planTemporal(job.temporal.mode, effects.lightingChanges(), job.lastFrame - job.firstFrame + 1);
    p.threads = threads;
    const bool wasOn = RayTiming::enabled();
    RayTiming::enable(true);
    const RayTimes before = RayTiming::totals();
    const Timer t0;
    renderFrames(accel, plan, job, effects.lightsMove(), p);
    p.wallSeconds = t0.seconds();
    p.embree = RayTiming::totals() - before;
    RayTiming::enable(wasOn);
    return p;
}

} // namespace trc
