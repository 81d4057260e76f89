// Following a record's gather to a later frame (docs/algorithms.md §1.9): the
// strata whose rays a moving source can now cross, or whose hit sits on one,
// are traced again; the hits whose direct light a moving light or a moving
// occluder can change are re-shaded with the same light samples; the rest is
// kept. Each stratum draws the random numbers its fresh gather would, so an
// update differs from a new gather at the same place only in the indirect light
// its kept hits reflect, and the staleness bounds that part.
#pragma once

#include "radiance/irradiance/irradiance_gather.h"
#include "radiance/temporal/change_detection.h"

namespace trc {

/// What a stratum of a followed gather needs at a later frame.
enum class StratumUpdate : uint8_t {
    Keep,    ///< nothing that moved can reach its ray or its hit's light
    Reshade, ///< the same hit, its direct light changed: shadow rays only
    Retrace  ///< its ray can meet a moved source, or its hit sits on one: traced again
};

/// A stratum of a followed gather as it is at a later frame.
struct StratumChange {
    uint32_t index = 0;
    StratumSample now;
    bool retraced = false; ///< traced again (its indirect light is new), else re-shaded
};

/// A re-shaded stratum's radiance (docs/algorithms.md §1.9): its radiance L with its hit's direct light D replaced by
/// D' (the same light samples at a later frame), at least 0.
inline Color3f reshadedRadiance(const Color3f &L, const Color3f &D, const Color3f &now) { return (L - D + now).max(0.0f); }

/// Which fields of a stratum an update changed, as the records journal writes them (radiance/temporal/journal.cpp).
/// kReshaded: its direct light alone changed and its radiance is reshadedRadiance of the old (recomputed on reading, the
/// same arithmetic, so bit for bit).
enum TraceField : uint8_t { kRadiance = 1, kDistance = 2, kHit = 4, kDirect = 8, kDirectTraced = 16, kReshaded = 32 };

/// A stratum an update changed: its index and its TraceField bits.
struct TraceChange {
    uint32_t index = 0;
    uint8_t fields = 0;
};

/// A followed gather brought from frame s to frame t: the strata that changed (the others are as at s).
struct UpdatedGather {
    std::vector<StratumChange> changes; ///< in stratum order
    size_t retraced = 0;                ///< strata traced again
    size_t reshaded = 0;                ///< hits re-shaded
    /// The relative error the kept indirect light can have at t (docs/algorithms.md §1.9): the share of the kept
    /// strata's radiance that is indirect light times the relative change of their direct light since they were traced.
    double staleness = 0.0;

    /// Brings g, the gather at s, to t in place (an update's successor takes its predecessor's trace: no second copy
    /// of it stands beside the first, docs/algorithms.md §1.10), and returns the strata whose fields changed.
    std::vector<TraceChange> applyTo(GatherTrace &g) const;
};

/// Where the emitters are at the gather's frame s and at frame t.
struct EmitterBounds {
    std::vector<Box3f> then, now;
};

/// What stratum i of `born` (gathered from `origin` in `frame` at frame s) needs at frame t, given the sources that
/// moved between s and t.
StratumUpdate stratumUpdate(const GatherTrace &born, const Frame &frame, const Point3f &origin, size_t i, const std::vector<ChangeSources::Moved> &moved,
                            const EmitterBounds &emitters);

/// The gather `born`, made at frame s at `at` in `frame`, brought to frame t (g's scene at t).
UpdatedGather updateGather(const GatherContext &g, const ChangeSources &sources, const GatherTrace &born, const RecordPlacement &at, const Frame &frame, int s,
                           int t, RayCounters &rays);

} // namespace trc
