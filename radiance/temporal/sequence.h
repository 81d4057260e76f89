// The temporal cache (Gautron et al. 2007): records that live for several
// frames. Each record keeps its birth frame t0 and lifespan n (from the
// reprojection estimate of its light at t0 + 1 and the temporal weighting
// function), moves with the object it sits on, and is replaced at the end of
// its life by a new record at the same point (in object space) if the point is
// still seen. Within its life the record's value is, by TemporalMode:
//   lifespan:     its value at t0;
//   extrapolated: value(t0) + (t - t0) (estimate(t0 + 1) - value(t0));
//   interpolated: value(R0) + (t - t0) (value(R1) - value(R0)) / n, R1 its replacement
//                 (two passes: the first creates the records and replacements, the second shades a frame
//                 once the first has made the replacements of every life in it, docs/algorithms.md §1.10);
// for radiance records per SH coefficient (Lambda and its spatial gradients).
// New records appear only where the frame's pixels lack coverage.
//
// This header is the frame loop over a sequence; the records over time are
// radiance/temporal/record_store.h, where a sequence stands and its journal
// (--resume) radiance/temporal/journal.h.
#pragma once

#include "radiance/temporal/frame_stats.h"
#include "radiance/temporal/temporal.h"

#include <functional>
#include <limits>

namespace trc {

struct TemporalJob {
    int firstFrame = 0, lastFrame = 0;
    RenderSettings render;
    CacheModeSettings cache;
    TemporalSettings temporal;
    TemporalMode mode = TemporalMode::Interpolated; ///< resolved: not Auto or Off
    bool neverExpire = false; ///< lighting never changes: records live for the whole sequence (auto)
    bool lightsMove = false;  ///< reprojected hits are re-shaded at t + 1 (shadow rays only)
    bool quiet = false;
    /// Interpolated: pass 2 shades no frame after this one; below firstFrame: pass 1 only (trc render
    /// --records-out). Shading a range A:B of the sequence: a state whose pass 1 is done, shadeNext A, shadeLast B.
    int shadeLast = std::numeric_limits<int>::max();
    /// delta_t_max (maxLifespanFor): the longest life of a record in frames, or kNever.
    int maxLifespan() const { return maxLifespanFor(temporal, mode); }
};

using TemporalFrameSink = std::function<void(int frame, const FrameResult &, const TemporalFrameStats &, const std::vector<RecordLife> &)>;

struct TemporalState; ///< where a sequence stands (radiance/temporal/journal.h)

/// Called after every frame of pass 1 and after every frame given to the sink; recordsChanged is false where
/// only shadeNext moved (pass 2 of interpolated): there is no journal entry to write.
using TemporalCheckpoint = std::function<void(TemporalState &, bool recordsChanged)>;

/// Renders frames firstFrame..lastFrame of accel's scene with records reused across frames, holding only the records
/// frames still to make or shade need (docs/algorithms.md §1.10); sink gets every frame in order as it is shaded
/// (interpolated: in the second pass, behind the first). With `state` (from readTemporalJournal)
/// it continues where that state stands and gives the sink only the frames not yet shaded; the output is
/// the same, bit for bit, as that of an uninterrupted run.
void renderTemporalSequence(Accel &accel, const ShadingPlan &plan, const TemporalJob &job, const TemporalFrameSink &sink,
                            TemporalState *state = nullptr, const TemporalCheckpoint &checkpoint = {});

} // namespace trc
