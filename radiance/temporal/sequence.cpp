#include "radiance/temporal/sequence.h"

#include "core/render/ray_timing.h"
#include "core/util/progress.h"
#include "core/util/timer.h"
#include "radiance/modes/shading.h"
#include "radiance/temporal/journal.h"
#include "radiance/temporal/record_store.h"

#include <optional>

namespace trc {

namespace {

/// Pass 1 at frame t (and, in the one-pass modes, the frame's caches for shading).
void recordsPass(Accel &accel, Accel *nextAccel, const ShadingPlan &plan, const TemporalJob &job, const ChangeSources *sources, int t, TemporalSequence &seq,
                 FrameCaches &caches, TemporalFrameStats &stats) {
    accel.setFrame(float(t));
    const Emitters emitters(accel);
    const Camera camera = frameCamera(accel.scene(), t, job.render);
    const StepContext c{accel, emitters, camera, plan, job, t, sources};
    seq.irradiance.expire(c, stats);
    seq.radiance.expire(c, stats);
    seq.fill(c, caches, job.mode);
    PlacedRecords placed;
    placed.traces = !job.neverExpire; // the estimate and the view of §1.5, §1.8: records that never expire need neither
    placeRecords(c.frameContext(), caches, stats.cache, &placed);
    seq.irradiance.adopt(c, caches, placed, false, seq.irradianceIds, stats);
    seq.radiance.adopt(c, caches, placed, true, seq.radianceIds, stats);
    const Timer t0;
    const RayTimes embree0 = RayTiming::totals();
    std::optional<Emitters> nextEmitters;
    std::optional<Camera> nextCamera;
    std::optional<StepContext> next;
    if (t < job.lastFrame && !job.neverExpire) {
        Accel &na = nextAccel ? *nextAccel : accel;
        if (nextAccel) nextAccel->setFrame(float(t + 1));
        nextEmitters.emplace(na);
        nextCamera.emplace(frameCamera(accel.scene(), t + 1, job.render));
        next.emplace(StepContext{na, *nextEmitters, *nextCamera, plan, job, t + 1, sources});
    }
    seq.irradiance.estimate(c, next ? &*next : nullptr, stats);
    seq.radiance.estimate(c, next ? &*next : nullptr, stats);
    stats.secondsEstimate = t0.seconds();
    stats.embreeSecondsEstimate = (RayTiming::totals() - embree0).seconds;
    if (sources && t < job.lastFrame) {
        seq.irradiance.detect(c, stats);
        seq.radiance.detect(c, stats);
    }
    seq.irradiance.census(t, stats);
    seq.radiance.census(t, stats);
}

FrameResult shade(Accel &accel, const ShadingPlan &plan, const TemporalJob &job, int t, const FrameCaches &caches, TemporalFrameStats &stats) {
    accel.setFrame(float(t));
    const Emitters emitters(accel);
    const Camera camera = frameCamera(accel.scene(), t, job.render);
    ProgressReporter progress(uint64_t(tileCount(job.render.width, job.render.height)),
                              "frame " + std::to_string(t) + " (" + std::to_string(t - job.firstFrame + 1) + "/" + std::to_string(job.lastFrame - job.firstFrame + 1) + ")",
                              job.quiet);
    FrameResult result = shadeFrame(FrameContext{accel, emitters, camera, t, job.render, job.cache, plan}, caches, &progress, stats.cache);
    progress.done();
    return result;
}

} // namespace

void renderTemporalSequence(Accel &accel, const ShadingPlan &plan, const TemporalJob &job, const TemporalFrameSink &sink, TemporalState *resume,
                            const TemporalCheckpoint &checkpoint) {
    TemporalState fresh;
    TemporalState &state = resume ? *resume : fresh;
    if (!state.sequence) state.sequence = std::make_shared<TemporalSequence>();
    TemporalSequence &seq = *state.sequence;
    const auto save = [&](bool recordsChanged) {
        if (checkpoint) checkpoint(state, recordsChanged);
    };
    // Re-shading a moving light's effect needs the scene at t and t + 1 at once.
    std::optional<Accel> next;
    if (job.lightsMove && !job.neverExpire) next.emplace(accel.scene());
    const bool twoPass = job.mode == TemporalMode::Interpolated;
    // docs/algorithms.md §1.8: where something moves, records' lives end at the changes it can make.
    std::optional<ChangeSources> sources;
    if (job.temporal.detectChanges && !job.neverExpire) sources.emplace(accel.scene(), job.firstFrame, job.lastFrame);
    const int firstRecords = std::max(job.firstFrame, state.recordsNext);
    seq.dropTraces(firstRecords); // a resumed journal holds the traces of every followed record it made
    // Once pass 1 has made frame t and every frame before u is shaded, no frame needs the lives that ended before
    // min(t, u): they are dropped, so that a sequence holds the records of the frames in flight, not of all it made.
    const auto retire = [&] {
        state.retired = std::min(std::max(job.firstFrame, state.shadeNext), state.recordsNext - 1);
        seq.retire(state.retired);
    };
    // Shades frame t from its caches, gives it to the sink and checkpoints.
    const auto deliver = [&](int t, const FrameCaches &caches, TemporalFrameStats &stats, bool recordsChanged) {
        const Timer t1;
        const FrameResult result = shade(accel, plan, job, t, caches, stats);
        stats.secondsFrame += t1.seconds();
        sink(t, result, stats, seq.lives(accel.scene(), t));
        state.shadeNext = t + 1;
        save(recordsChanged);
    };
    // Interpolated pass 2: shades the frames not yet shaded before `before` (those whose records pass 1 has settled).
    const auto shadeBefore = [&](int before) {
        for (int t = std::max(job.firstFrame, state.shadeNext); t < before && t <= job.shadeLast; ++t) {
            TemporalFrameStats stats = state.passOne[size_t(t - job.firstFrame)];
            const Timer t1;
            accel.setFrame(float(t));
            FrameCaches caches(accel.bounds(), job.cache);
            const Emitters emitters(accel);
            const Camera camera = frameCamera(accel.scene(), t, job.render);
            seq.fill(StepContext{accel, emitters, camera, plan, job, t}, caches, job.mode);
            stats.secondsFrame += t1.seconds();
            deliver(t, caches, stats, false);
        }
        retire();
    };
    ProgressReporter records(uint64_t(std::max(0, job.lastFrame - firstRecords + 1)), "records (pass 1 of 2)", job.quiet || !twoPass);
    for (int t = firstRecords; t <= job.lastFrame; ++t) {
        TemporalFrameStats stats;
        stats.lifespanHistogram.assign(size_t(std::min(job.maxLifespan(), kLifespanBins)), 0);
        accel.setFrame(float(t)); // the caches' octree spans frame t's scene (not the previous frame's)
        const Timer t0;
        FrameCaches caches(accel.bounds(), job.cache);
        recordsPass(accel, next ? &*next : nullptr, plan, job, sources ? &*sources : nullptr, t, seq, caches, stats);
        stats.secondsFrame = t0.seconds();
        state.recordsNext = t + 1;
        if (twoPass) {
            state.passOne.push_back(stats);
            records.update(1);
            save(true);
            shadeBefore(seq.settledBefore(t, job.lastFrame, job.neverExpire));
            continue;
        }
        deliver(t, caches, stats, true);
        retire();
    }
    records.done();
    seq.dropTraces(kNever); // pass 1 is done: no frame updates a record again
    if (twoPass) shadeBefore(job.lastFrame + 1);
}

} // namespace trc
