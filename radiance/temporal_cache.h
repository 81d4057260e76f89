// The temporal cache (Gautron et al. 2007): records that live for several
// frames. Each record keeps its birth frame t0 and lifespan n (from the
// reprojection estimate of its light at t0 + 1 and the temporal weighting
// function), moves with the object it sits on, and is replaced at the end of
// its life by a new record at the same point (in object space) if the point is
// still seen. Within its life the record's value is, by TemporalMode:
//   lifespan:     its value at t0;
//   extrapolated: value(t0) + (t - t0) (estimate(t0 + 1) - value(t0));
//   interpolated: value(R0) + (t - t0) (value(R1) - value(R0)) / n, R1 its replacement
//                 (two passes: the first creates every record and replacement, the second shades);
// for radiance records per SH coefficient (Lambda and its spatial gradients).
// New records appear only where the frame's pixels lack coverage.
#pragma once

#include "radiance/cache_mode.h"
#include "radiance/temporal.h"

#include <functional>

namespace trc {

/// What one frame of a temporal sequence did.
struct TemporalFrameStats {
    uint64_t created = 0;   ///< new hemisphere samplings, replacements included
    uint64_t replaced = 0;  ///< records replaced at the end of their life
    uint64_t alive = 0;     ///< records used by the frame
    uint64_t expired = 0;   ///< records whose life ended at this frame (replaced or dropped)
    /// Lifespans of the alive records: lifespanHistogram[n - 1] for n = 1..maxLifespan; neverExpire counts the rest.
    std::vector<uint64_t> lifespanHistogram;
    uint64_t neverExpire = 0;
    double secondsEstimate = 0.0; ///< reprojection estimates of the new records (pass 1)
    CacheFrameStats cache;        ///< placement and shading of the frame
};

/// An alive record for --debug-records: where it is and how long it lives (0: never expires).
struct RecordLife {
    Point3f p;
    int lifespan = 0;
    bool radiance = false;
    uint32_t id = 0;     ///< the record's index among the sequence's records of its kind
    uint32_t object = 0; ///< the object it sits on
    bool moves = false;  ///< it follows that object's animation
};

struct TemporalJob {
    int firstFrame = 0, lastFrame = 0;
    RenderSettings render;
    CacheModeSettings cache;
    TemporalSettings temporal;
    TemporalMode mode = TemporalMode::Interpolated; ///< resolved: not Auto or Off
    bool neverExpire = false; ///< lighting never changes: records live for the whole sequence (auto)
    bool lightsMove = false;  ///< reprojected hits are re-shaded at t + 1 (shadow rays only)
    bool quiet = false;
};

using TemporalFrameSink = std::function<void(int frame, const FrameResult &, const TemporalFrameStats &, const std::vector<RecordLife> &)>;

/// Renders frames firstFrame..lastFrame of accel's scene with records reused across frames; sink gets every
/// frame in order as it is shaded (interpolated: in the second pass).
void renderTemporalSequence(Accel &accel, const ShadingPlan &plan, const TemporalJob &job, const TemporalFrameSink &sink);

} // namespace trc
