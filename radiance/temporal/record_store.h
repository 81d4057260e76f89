// The records of a temporal sequence over time, one store per record kind: a
// record's value at any frame of its life (by the temporal mode, carried with
// the object it sits on), the end of its life and its replacement, its
// lifespan from the reprojection estimate of its light at the next frame, and
// the records alive at a frame put into that frame's caches
// (radiance/temporal/sequence.h says what the modes do). Shared by the frame
// loop (sequence.cpp) and the records journal (journal.cpp).
#pragma once

#include "radiance/modes/placement.h"
#include "radiance/temporal/change_detection.h"
#include "radiance/temporal/gather_update.h"
#include "radiance/temporal/sequence.h"

#include <optional>
#include <utility>

namespace trc {

/// One frame's scene state and what the steps of a frame share.
struct StepContext {
    const Accel &accel;
    const Emitters &emitters;
    const Camera &camera;
    const ShadingPlan &plan;
    const TemporalJob &job;
    int frame;
    const ChangeSources *sources = nullptr; ///< what can change light over the sequence; null: no change detection
    /// The same frame as the cache modes see it.
    FrameContext frameContext() const { return {accel, emitters, camera, frame, job.render, job.cache, plan}; }
};

/// A record that lives for several frames, a link of its chain of replacements. Every value it holds (born,
/// estimate) is expressed at its birth pose: a record on a moving object is carried to frame t by
/// pose(t) * bornPose^-1.
template <class R> struct Persistent {
    /// A record's radius and unclamped radius (birth-pose lengths) from frame `from` on.
    struct Radii {
        int from = 0;
        float radius = 0.0f, unclampedRadius = 0.0f;
    };
    uint32_t id = 0;            ///< its number in the store, in the order records are made (Store::add)
    R born;                     ///< as gathered at t0 (world space at t0), with the radii clamping gave it at t0
    RecordPlacement at;         ///< where it was gathered
    uint64_t pixel = 0;         ///< the pixel its first ancestor was placed at: its random stream
    bool moves = false;         ///< sits on an animated object and follows it
    Similarity bornPose;        ///< that object's transform at t0
    int t0 = 0, n = kNever;     ///< birth frame and lifespan
    std::optional<R> estimate;  ///< extrapolated: the reprojection estimate of its value at t0 + 1
    int successor = -1;         ///< its replacement at t0 + n (its id in the same store)
    RecordView view;            ///< what its gather saw, for change detection (docs/algorithms.md §1.8)
    /// Interpolated, where a detected change ended its life: its value gathered at t0 + n - 1, the last frame before
    /// the change, which its piece of the chain ends at (it does not blend across the change into its successor).
    std::optional<R> end;
    /// Its gather follows it (docs/algorithms.md §1.9): a static record in a sequence whose changes are detected keeps
    /// its gather for its life, is brought to each later frame by an update, ends where that update has changed by
    /// more than a^t, and the update (shadow rays and the strata that moving sources can cross) is its successor.
    bool followed = false;
    int checkAt = 0;            ///< followed: the next frame its update is made at (docs/algorithms.md §1.9)
    GatherTrace trace;          ///< its gather: until the estimate is made, or for the life of a followed record
    /// An update's successor, until the journal entry of its birth frame: the strata the update changed in the trace it
    /// took from its predecessor (the entry writes them, not the whole trace).
    std::optional<std::vector<TraceChange>> traceChanges;
    /// The radii neighbour clamping gave it at frames after t0, by frame: a clamping at frame t shrinks the record
    /// for frames t on only, so pass 2 of interpolated shades each frame with the radii in force at that frame
    /// (docs/algorithms.md §1.6).
    std::vector<Radii> narrowed;
    bool aliveAt(int t) const { return t >= t0 && (n == kNever || t - t0 < n); }
    /// Its life is over before frame t: no frame from t on is in it.
    bool endedBefore(int t) const { return n != kNever && t0 + n <= t; }
    /// Its life ends at frame t: it is replaced there, or dropped.
    bool endsAt(int t) const { return n != kNever && t0 + n == t; }
    /// Its radii in force at frame t >= t0.
    Radii radiiAt(int t) const {
        for (auto it = narrowed.rbegin(); it != narrowed.rend(); ++it)
            if (it->from <= t) return *it;
        return {t0, born.radius, born.unclampedRadius};
    }
    /// Its radii from frame t on, t at least every frame set before: at t0 those it is born with, later an entry
    /// of `narrowed` where they differ from those in force.
    void setRadii(int t, float radius, float unclampedRadius) {
        if (t == t0) {
            born.radius = radius;
            born.unclampedRadius = unclampedRadius;
            return;
        }
        const Radii now = radiiAt(t);
        if (now.radius == radius && now.unclampedRadius == unclampedRadius) return;
        if (now.from == t) narrowed.back() = {t, radius, unclampedRadius};
        else narrowed.push_back({t, radius, unclampedRadius});
    }

    /// The bytes it takes: the struct and what its vectors hold (capacity).
    size_t bytes() const;

    /// Checkpoints (core/util/binary_io.h, record_io.cpp): every field above but the id and the trace, in order (the records
    /// journal writes a followed record's trace, radiance/temporal/journal.cpp); read refuses an object not below `objects`, a lifespan below 1 and radii
    /// narrowed at frames not after t0 or not ascending. The successor is the store's to check.
    void write(BinaryWriter &w) const;
    static Persistent read(BinaryReader &in, size_t objects);
};

/// The records of one kind over the sequence: those some frame still to be made or shaded needs, in the order they were
/// made (ascending ids).
template <class R> class Store {
public:
    std::vector<Persistent<R>> records;
    uint32_t made = 0; ///< records made so far: the id of the next

    /// Appends p as the next record made (its id: `made`); returns its index in `records`.
    size_t add(Persistent<R> &&p);
    /// The record of the given id, null where it is not held (retired, or not made).
    const Persistent<R> *find(int64_t id) const;
    Persistent<R> *find(int64_t id) { return const_cast<Persistent<R> *>(std::as_const(*this).find(id)); }
    /// Interpolated: the first frame whose records' values pass 1 of frame t has not settled, or t + 1: the birth of the
    /// earliest record alive at t or later whose end (its successor's value, or its end value) is still to come.
    int settledBefore(int t) const;
    /// Drops the records whose lives ended before frame t: once pass 1 has made frame t and every frame before t is
    /// shaded, no frame needs them (a successor outlives its predecessor, so no kept record refers to a dropped one).
    void retire(int t);

    /// The transform that carries record p from its birth pose to frame t.
    Similarity toFrame(const Scene &scene, const Persistent<R> &p, int t) const;
    /// Where the record is at frame t.
    Point3f positionAt(const Scene &scene, const Persistent<R> &p, int t) const { return toFrame(scene, p, t).point(p.born.p); }
    /// The record's value at frame t by the temporal mode, placed at frame t.
    R valueAt(const Scene &scene, const Persistent<R> &p, int t, TemporalMode mode) const;

    /// Ends the lives that end at frame t, and those of followed records whose light has changed by more than a^t
    /// since their birth (docs/algorithms.md §1.9); a record still seen is replaced by a new one at the same point:
    /// a followed one by its update, any other by a new gather.
    void expire(const StepContext &c, TemporalFrameStats &stats);
    /// Frees the traces of the records not alive at frame t and not ending there: no frame from t on updates them
    /// (t = kNever: every trace); and every record's traceChanges: the journal entries before t are written.
    void dropTraces(int t);
    /// Inserts the records alive at frame t into the frame's cache, their index there in ids (cache id -> store index).
    void fill(const StepContext &c, FrameCaches &caches, TemporalMode mode, std::vector<size_t> &ids) const;
    /// Counts the records alive at frame t and their lifespans, and the records held and their bytes.
    void census(int t, TemporalFrameStats &stats) const;
    /// Adopts the records the frame's placement passes made; records the radii neighbor clamping changed, from
    /// frame t on.
    void adopt(const StepContext &c, FrameCaches &caches, PlacedRecords &placed, bool radianceKind, std::vector<size_t> &ids,
               TemporalFrameStats &stats);
    /// The lifespans of the records born at frame t, from the reprojection estimate of their light at t + 1
    /// (next: frame t + 1; null at the sequence's last frame).
    void estimate(const StepContext &c, const StepContext *next, TemporalFrameStats &stats);
    /// Change detection (docs/algorithms.md §1.8): ends at t + 1 the life of every record alive at t whose light can
    /// have changed over step t -> t + 1; interpolated gathers the end value at t of those born before t.
    void detect(const StepContext &c, TemporalFrameStats &stats);
};

/// The dark floor of the lifespans of the records born at frame t (docs/algorithms.md §1.3): 1e-3 x the mean
/// magnitude of those records, at least 1e-12; records of non-finite magnitude are left out of the mean.
template <class R> double lifespanFloor(const std::vector<Persistent<R>> &records, int t, TauKind tau);

/// Both kinds' stores of a sequence.
struct TemporalSequence {
    Store<IrradianceRecord> irradiance;
    Store<RadianceRecord> radiance;
    std::vector<size_t> irradianceIds, radianceIds; ///< frame cache id -> store index, of the frame being built

    void fill(const StepContext &c, FrameCaches &caches, TemporalMode mode);
    /// Both stores' Store::dropTraces.
    void dropTraces(int t) {
        irradiance.dropTraces(t);
        radiance.dropTraces(t);
    }
    /// Interpolated, after pass 1 of frame t of a sequence ending at `last`: every frame before the one returned can
    /// be shaded (Store::settledBefore; all of them at the last frame, and where records never expire).
    int settledBefore(int t, int last, bool neverExpire) const {
        return t >= last || neverExpire ? last + 1 : std::min(irradiance.settledBefore(t), radiance.settledBefore(t));
    }
    /// Both stores' Store::retire.
    void retire(int t) {
        irradiance.retire(t);
        radiance.retire(t);
    }
    /// The records alive at frame t (--debug-records).
    std::vector<RecordLife> lives(const Scene &scene, int t) const;
};

} // namespace trc
