// Change detection during a record's life (docs/algorithms.md §1.8): what a
// record's gather saw, kept for the record's life, and the test made every
// frame of whether anything that moves can have changed the light the record
// holds. The one-frame estimate at birth (τ, §1.2, §1.5) measures the change a
// motion makes while it keeps going as it did at the record's birth; this test
// catches what that estimate cannot see: a motion that starts, stops or jumps,
// an object that enters or leaves the record's view or its hits' shadow rays,
// a light that appears, jumps or goes. The camera is not a source: its motion
// alone never ends a life.
#pragma once

#include "core/render/accel.h"
#include "core/util/frame.h"
#include "radiance/irradiance/irradiance_gather.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace trc {

class BinaryReader;
class BinaryWriter;

using Box3f = Eigen::AlignedBox3f;

/// What a record's gather saw, in world space at the record's birth.
struct RecordView {
    Box3f view;                   ///< the record's point and its gather's hit points; a miss is clipped to the scene's bounds
    Box3f hits;                   ///< the hit points alone (empty when every ray missed)
    std::vector<Point3f> samples; ///< up to kViewSamples hit points spread over the strata: where light events are tested
    uint64_t touched = 0; ///< the sources whose motion met the view over its birth step t0 -> t0 + 1 (ChangeSources::bit)

    /// Checkpoints (core/util/binary_io.h): every field above, in order.
    void write(BinaryWriter &w) const;
    static RecordView read(BinaryReader &in);
};

/// The most hit points a view keeps for light events.
inline constexpr size_t kViewSamples = 16;
/// A sample hit is kept pulled this fraction of its distance toward the record, on the side of its surface the record
/// saw, so that a shadow ray from it to a light behind that surface meets the surface.
inline constexpr float kSamplePull = 1e-3f;

/// The view of a gather made at p in frame `frame` (its strata's local directions) in a scene of bounds `scene`.
RecordView recordView(const GatherTrace &trace, const Frame &frame, const Point3f &p, const Box3f &scene);

/// Whether box b meets the convex hull of boxes h and l (where shadow rays from points of h to points of l run).
bool meetsHull(const Box3f &b, const Box3f &h, const Box3f &l);

/// The box of b's eight corners carried by d.
Box3f movedBox(const Box3f &b, const Similarity &d);

/// The view of a record on a moving object, carried by d (the object's motion since the record's birth): each box
/// joined with its image, since the hits may sit on static objects or on the record's own; the sample hits stay.
RecordView viewAt(const RecordView &v, const Similarity &d);

/// The things that can change light between two frames: animated objects (emitting or not) and animated point and
/// spot lights, with their bounds at every frame of a sequence and, over every step t -> t + 1, whether they move and
/// the run of alike steps (at rest, or moving at rates within a factor of 2) the step belongs to.
class ChangeSources {
public:
    /// The sources of `scene` over frames first..last (bounds up to last + 1).
    ChangeSources(const Scene &scene, int first, int last);

    size_t size() const { return sources_.size(); }
    /// The bit of source k in RecordView::touched; sources past 63 share bit 63.
    static uint64_t bit(size_t k) { return uint64_t(1) << std::min<size_t>(k, 63); }

    /// The sources whose motion over step t -> t + 1 meets the view (docs/algorithms.md §1.8): a moving source's
    /// bounds at t or t + 1 overlap the view box, or the convex hull of the hits' box and an emitter's bounds (where
    /// the hits' shadow rays run). An emitter's own light is tested by lights(), not here.
    uint64_t touching(const RecordView &v, int t) const;
    /// Whether source k's motion over step t is not alike that over step t0 (the step the record's tau measured).
    bool motionChanged(size_t k, int t0, int t) const { return segment(k, t) != segment(k, t0); }
    /// Whether source k's motion changes at step t (it differs from step t - 1's).
    bool motionStartsAt(size_t k, int t) const { return t > first_ && segment(k, t) != segment(k, t - 1); }
    bool emitter(size_t k) const { return sources_[k].emitter; }
    /// Whether emitter k, where it is at t or at t + 1, reaches one of the view's sample hits unoccluded (shadow rays
    /// to its bounds' centre and corners, through accel at frame t; the emitter's own surfaces do not occlude).
    bool lights(const Accel &accel, const RecordView &v, size_t k, int t, RayCounters &rays) const;

    /// A source that moved between two frames, with its bounds at both.
    struct Moved {
        int object = -1; ///< the object, or -1 for a point light
        bool emitter = false;
        Box3f then, now; ///< its bounds at the first frame and at the last
    };
    /// The sources that move over some step from frame s to frame t (s <= t).
    std::vector<Moved> movedBetween(int s, int t) const;
    /// Every emitter's world bounds at frame t (emitting objects and point lights, animated or not).
    std::vector<Box3f> emittersAt(int t) const;

    /// Whether a life born at t0 can have its light changed over step t -> t + 1 (t >= t0) in a way its tau did not
    /// measure: the sources that touch it differ from those at its birth (one entered or left its view, started or
    /// stopped), one that touches it moves otherwise than over the step t0 -> t0 + 1 its tau measured, or an emitter
    /// whose motion changes at t (appears, jumps, stops, goes) lights its hits. Over its birth step (t = t0) tau saw
    /// every motion its gather hit but not a source that starts touching it there: that ends the life too.
    bool changed(const Accel &accel, const RecordView &v, int t0, int t, RayCounters &rays) const;

private:
    struct Source {
        bool emitter = false;
        int object = -1;             ///< the object, or -1 for a point light
        size_t light = SIZE_MAX;     ///< its index among the emitters, if it is one
        std::vector<Box3f> bounds;     ///< world bounds at frames first..last + 1
        std::vector<uint32_t> segment; ///< per step first..last: the run of alike motions the step belongs to
        std::vector<uint8_t> moves;    ///< per step first..last: its pose changes over the step
    };
    size_t step(int t) const { return size_t(std::clamp(t, first_, last_) - first_); }
    const Box3f &bounds(size_t k, int t) const { return sources_[k].bounds[size_t(t - first_)]; }
    uint32_t segment(size_t k, int t) const { return sources_[k].segment[step(t)]; }
    bool moves(size_t k, int t) const { return sources_[k].moves[step(t)] != 0; }
    /// Whether b overlaps the bounds of source k at t or at t + 1.
    bool meets(size_t k, int t, const Box3f &b) const { return b.intersects(bounds(k, t)) || b.intersects(bounds(k, t + 1)); }
    /// Whether the bounds of source k at t or at t + 1 meet the convex hull of the hits' box and a light's box.
    bool meetsShadows(size_t k, int t, const Box3f &hits, const Box3f &light) const;
    std::vector<Source> sources_;
    size_t lightCount_ = 0;            ///< every emitter, animated or not: emitting objects and point lights
    std::vector<Box3f> emitterBounds_; ///< the emitters' world bounds at frames first..last + 1: [(t - first) * lightCount_ + e]
    int first_ = 0, last_ = 0;
};

} // namespace trc
