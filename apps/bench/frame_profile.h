// Where the frames of a cache-mode render spend their time (`trc bench frame`): the frames
// rendered as `trc render` renders them, with the Embree query timer (RayTiming) on, and the
// time counters the cache modes keep, summed over the frames.
#pragma once

#include "apps/render/render_settings.h"
#include "core/render/ray_timing.h"
#include "core/util/stats.h"
#include "radiance/temporal/temporal.h"

#include <string>
#include <vector>

namespace trc {

/// What a job's frames did, summed over the frames.
struct FrameProfile {
    TemporalPlan temporal;             ///< what the job's records did over its frames
    int frames = 0;
    int threads = 1;                   ///< threads the frames ran on
    double wallSeconds = 0.0;          ///< wall-clock time of the frames (not the scene, BVH or BRDF SH tables)
    std::vector<double> frameSeconds;  ///< each frame's wall-clock time (temporal: its work in both passes)
    RayTimes embree;                   ///< Embree queries and the thread-seconds inside them
    RayCounters rays;                  ///< rays as the frames report them
    LookupCounters lookups;            ///< shading lookups and SH rotations, with their thread-seconds
    double shProjectionSeconds = 0.0;  ///< thread-seconds projecting placed radiance records on SH
    double shGradientSeconds = 0.0;    ///< thread-seconds of their SH gradients
    double recordsSeconds = 0.0;        ///< wall-clock time of the record placement passes
    double estimateSeconds = 0.0;       ///< wall-clock time of the temporal reprojection estimates
    double shadingSeconds = 0.0;        ///< wall-clock time of the shading passes
    double recordsEmbreeSeconds = 0.0;  ///< thread-seconds inside Embree during the placement passes
    double estimateEmbreeSeconds = 0.0; ///< during the estimates
    double followSeconds = 0.0;         ///< wall-clock time of the ends of lives: followed records' updates, replacements
    double followEmbreeSeconds = 0.0;   ///< during them
    double shadingEmbreeSeconds = 0.0;  ///< during the shading passes

    /// What the frames could use: wall-clock time x threads.
    double threadSeconds() const { return wallSeconds * double(threads); }
    /// The mean wall-clock time of the frames after the first (the first places every record; NaN for one frame).
    double secondsAfterFirstFrame() const;
};

/// One part of the frames' thread-seconds.
struct TimePart {
    std::string name;
    double threadSeconds = 0.0; ///< per frame
};

/// The mean frame's thread-seconds by where they go: inside Embree; SH rotation; SH projection and SH
/// gradients of placed records; radiance lookups (rotations excluded); irradiance lookups; the reprojection
/// estimate, the ends of lives (followed records' updates and replacements), the rest of the placement passes and
/// the rest of the shading passes (each its wall-clock time x
/// threads less the parts above inside it); the rest of the frame. Disjoint; they sum to threadSeconds() / frames.
std::vector<TimePart> timeBreakdown(const FrameProfile &p);

/// The mean frame's Embree thread-seconds by phase: placement, estimate, ends of lives (updates and replacements),
/// shading, the rest of the frame (change detection's shadow rays, BVH commits).
std::vector<TimePart> embreeByPhase(const FrameProfile &p);

/// The mean wall-clock time of a direct-light-only pt frame (--bounces 0) of job's frames at job's size and
/// spp: the floor of a cache frame, its camera and shadow rays (and MIS's BSDF rays toward emitters).
double directLightFrameSeconds(Accel &accel, const RenderJob &job);

/// Renders job's frames (job.mode diffuse or radiance) of accel's scene on the current `threads` threads,
/// with RayTiming on; the shading plan (BRDF SH tables) is built before the clock starts.
FrameProfile profileFrames(Accel &accel, const RenderJob &job, int threads);

} // namespace trc
