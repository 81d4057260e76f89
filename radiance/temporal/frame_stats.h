// What one frame of a temporal sequence reports: its statistics (kept in the
// records journal for pass 2 of interpolated caching) and its alive records.
#pragma once

#include "radiance/modes/cache_frame.h"

#include <cstdint>
#include <vector>

namespace trc {

/// The most bins of a frame's lifespan histogram: the last one counts every finite lifespan at least this long.
inline constexpr int kLifespanBins = 64;

/// What one frame of a temporal sequence did.
struct TemporalFrameStats {
    uint64_t created = 0;   ///< new hemisphere samplings, replacements included
    uint64_t replaced = 0;  ///< records replaced at the end of their life
    uint64_t alive = 0;     ///< records used by the frame
    uint64_t expired = 0;   ///< records whose life ended at this frame (replaced or dropped)
    uint64_t changeEnded = 0; ///< lives change detection ended at the next frame (docs/algorithms.md §1.8)
    /// Followed records (docs/algorithms.md §1.9): lives their update ended at this frame, replacements made by an
    /// update (the rest were gathered anew), and the strata those updates and the end values traced again and re-shaded.
    uint64_t followEnded = 0, updated = 0, strataRetraced = 0, strataReshaded = 0;
    /// The ends of lives (pass 1): the updates of followed records and every replacement, and the thread-seconds inside
    /// Embree during them (0 unless RayTiming is on).
    double secondsFollow = 0.0, embreeSecondsFollow = 0.0;
    /// Lifespans of the alive records: lifespanHistogram[n - 1] for n = 1..min(maxLifespan, kLifespanBins), the last bin
    /// also counting longer finite ones; neverExpire counts the rest.
    std::vector<uint64_t> lifespanHistogram;
    uint64_t neverExpire = 0;
    double secondsEstimate = 0.0; ///< reprojection estimates of the new records (pass 1)
    double secondsFrame = 0.0;    ///< wall time of all the frame's work in both passes (expiry, replacements, placement, estimates, shading)
    double embreeSecondsEstimate = 0.0; ///< thread-seconds inside Embree during them (0 unless RayTiming is on)
    double secondsChangeDetection = 0.0; ///< change detection over the step to the next frame, end values included (pass 1)
    /// The records a store holds after pass 1 of the frame (alive, and kept for frames not yet shaded) and their bytes.
    struct Held {
        uint64_t records = 0, bytes = 0;
    } heldIrradiance, heldRadiance;
    CacheFrameStats cache;        ///< placement and shading of the frame

    /// Checkpoints (core/util/binary_io.h): every field above, in order.
    void write(BinaryWriter &w) const;
    static TemporalFrameStats read(BinaryReader &in);
};

/// An alive record for --debug-records: where it is and how long it lives (0: never expires).
struct RecordLife {
    Point3f p;
    int lifespan = 0;
    bool radiance = false;
    uint32_t id = 0;     ///< the record's id among the sequence's records of its kind (in the order they were made)
    uint32_t object = 0; ///< the object it sits on
    bool moves = false;  ///< it follows that object's animation
};

} // namespace trc
