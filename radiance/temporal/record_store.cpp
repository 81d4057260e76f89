#include "radiance/temporal/record_store.h"

#include "core/render/ray_timing.h"
#include "core/sh/sh_basis.h"
#include "core/util/sampling.h"
#include "core/util/timer.h"
#include "radiance/temporal/gather_update.h"
#include "radiance/temporal/reprojection.h"
#include "radiance/temporal/temporal_record.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace trc {

namespace {

/// Seed salt of re-shading, apart from the record and pixel streams.
constexpr uint64_t kReshadeSalt = 0x2545f4914f6cdd1dull;

Frame recordFrame(const IrradianceRecord &r) { return Frame(r.n); }
Frame recordFrame(const RadianceRecord &r) { return r.frame; }

IrradianceRecord fromStrata(const IrradianceRecord &, const HemisphereStrata &h, const Frame &f, const RecordPlacement &at, const StepContext &c) {
    return irradianceRecordFromStrata(h, f, at, c.job.cache.gather, sceneExtent(c.accel));
}
RadianceRecord fromStrata(const RadianceRecord &, const HemisphereStrata &h, const Frame &f, const RecordPlacement &at, const StepContext &c) {
    return radianceRecordFromStrata(h, c.plan.borders, f, at, c.job.cache.gather, sceneExtent(c.accel));
}

IrradianceRecord gatherAt(const IrradianceRecord &, const RecordPlacement &at, const Frame &, const StepContext &c, PCG32 &rng, RayCounters &rays,
                          GatherTrace *trace) {
    return computeIrradianceRecord(GatherContext{c.accel, c.emitters, c.job.cache.gather}, at, rng, rays, trace);
}
RadianceRecord gatherAt(const RadianceRecord &, const RecordPlacement &at, const Frame &frame, const StepContext &c, PCG32 &rng, RayCounters &rays,
                        GatherTrace *trace) {
    return computeRadianceRecord(GatherContext{c.accel, c.emitters, c.job.cache.gather}, c.plan.borders, at, rng, rays, {nullptr, trace, &frame});
}

IrradianceCache &cacheOf(FrameCaches &c, const IrradianceRecord *) { return c.irradiance; }
RadianceCache &cacheOf(FrameCaches &c, const RadianceRecord *) { return c.radiance; }

TemporalFrameStats::Held &heldOf(TemporalFrameStats &s, const IrradianceRecord *) { return s.heldIrradiance; }
TemporalFrameStats::Held &heldOf(TemporalFrameStats &s, const RadianceRecord *) { return s.heldRadiance; }

/// An object's transform at frame t.
Similarity pose(const Scene &scene, uint32_t object, int t) { return scene.objects[object].track.eval(float(t)); }

/// Frame t's camera sees p: inside the image and not hidden (one ray, counted as a camera ray).
bool stillSeen(const StepContext &c, const Point3f &p, RayCounters &rays) {
    float px, py;
    if (!c.camera.project(p, px, py) || px < 0.0f || py < 0.0f || px >= float(c.job.render.width) || py >= float(c.job.render.height)) return false;
    ++rays.camera;
    const Vector3f v = p - c.camera.eye;
    const float d = v.norm();
    // A point at the eye (d == 0, or so close that |v| underflows) is not seen: no camera ray reaches a surface at
    // distance 0, and v / d would be NaN.
    if (!(d > 0.0f)) return false;
    Hit hit;
    return !c.accel.intersect(Ray(c.camera.eye, v / d), hit) || hit.t >= d * (1.0f - 1e-3f) - 1e-4f * c.accel.sceneScale();
}

/// A gather hit's radiance with its direct light re-shaded at t + 1: L + D_{t+1}(x') - D_t(x), both by
/// the same light samples (shadow rays only), so what does not change cancels exactly.
Color3f reshaded(const StepContext &c, const StepContext &next, const Hit &h, const Point3f &hNext, const Point3f &p, const Point3f &pNext,
                 const Color3f &L, size_t index, size_t stratum, RayCounters &rays) {
    const Scene &scene = c.accel.scene();
    const ShadingPoint now = makeShadingPoint(scene, h, (p - h.p).normalized());
    if (now.material->isEmitter()) return L;
    const Similarity d = objectStep(scene, h.object, c.frame);
    Hit hn = h;
    hn.p = hNext;
    hn.ng = d.normal(h.ng);
    hn.ns = d.normal(h.ns);
    const ShadingPoint then = makeShadingPoint(scene, hn, (pNext - hn.p).normalized());
    const PathTracerSettings &pt = c.job.cache.gather.pathTracing;
    PCG32 a = sampleRng(c.job.render.seed ^ kReshadeSalt, uint32_t(c.frame), uint64_t(index), uint32_t(stratum)), b = a;
    const Color3f before = directLight(c.accel, c.emitters, now, pt.mis, pt.lightSamples, a, rays);
    const Color3f after = directLight(next.accel, next.emitters, then, pt.mis, pt.lightSamples, b, rays);
    return (L + after - before).max(0.0f);
}

/// A record's placement carried by its object's motion d.
RecordPlacement carried(const RecordPlacement &at, const Similarity &d) {
    RecordPlacement out = at;
    out.p = d.point(at.p);
    out.n = d.normal(at.n);
    out.ng = d.normal(at.ng);
    return out;
}

/// Whether a record made at c's frame follows its gather (docs/algorithms.md §1.9): it is static, and the sequence
/// detects changes (so it knows what moves); a record on a moving object sees everything move and is gathered anew.
template <class R> bool follows(const StepContext &c, const Persistent<R> &p) { return c.sources && !p.moves; }

/// A followed record's gather brought to c's frame, and its value there for the follow test: the born value with the
/// changed strata's share replaced (only what the test reads: E, or the order and Lambda).
template <class R> struct Followed {
    UpdatedGather gather;
    R value;
};

// docs/algorithms.md §3.2: E = (pi / MN) sum L_jk, so a changed stratum moves E by (pi / MN) (L' - L).
IrradianceRecord changedValue(const IrradianceRecord &born, const GatherTrace &trace, const UpdatedGather &u) {
    IrradianceRecord v;
    v.E = born.E;
    const float w = float(M_PI) / float(trace.strata.M * trace.strata.N);
    for (const StratumChange &c : u.changes) v.E += w * (c.now.radiance - trace.strata.radiance[c.index]);
    return v;
}

// docs/algorithms.md §2.1: lambda_lm = sum_i L_i Y_lm(w_i) 2 pi / (MN), so a changed stratum moves it by that of L' - L.
RadianceRecord changedValue(const RadianceRecord &born, const GatherTrace &trace, const UpdatedGather &u) {
    RadianceRecord v;
    v.order = born.order;
    std::vector<double> lambda(born.lambda.begin(), born.lambda.end()), y(size_t(born.order * born.order));
    const double w = 2.0 * M_PI / double(trace.strata.M * trace.strata.N);
    for (const StratumChange &c : u.changes) {
        const Eigen::Array3d dL = (c.now.radiance - trace.strata.radiance[c.index]).cast<double>() * w;
        if ((dL == 0.0).all()) continue;
        shEvalBasis<double>(born.order - 1, trace.strata.dirs[c.index].cast<double>(), y.data());
        for (size_t k = 0; k < y.size(); ++k)
            for (int ch = 0; ch < 3; ++ch) lambda[k * 3 + size_t(ch)] += y[k] * dL[ch];
    }
    v.lambda.assign(lambda.begin(), lambda.end());
    return v;
}

template <class R> Followed<R> followTo(const StepContext &c, const Persistent<R> &p, RayCounters &rays) {
    UpdatedGather u = updateGather(GatherContext{c.accel, c.emitters, c.job.cache.gather}, *c.sources, p.trace, p.at, recordFrame(p.born), p.t0, c.frame, rays);
    R v = changedValue(p.born, p.trace, u);
    return {std::move(u), std::move(v)};
}

/// The end value a followed record's update gives at c's frame: its strata with the update's changes (the trace stays
/// the record's).
template <class R> R updatedValue(const StepContext &c, const Persistent<R> &p, const UpdatedGather &u) {
    HemisphereStrata h = p.trace.strata;
    for (const StratumChange &s : u.changes) {
        h.radiance[s.index] = s.now.radiance;
        h.distance[s.index] = s.now.distance;
    }
    return fromStrata(p.born, h, recordFrame(p.born), p.at, c);
}

/// The successor a followed record's update makes at c's frame: it takes the record's trace and applies the update
/// to it in place (docs/algorithms.md §1.10), keeping the changes for the journal entry.
template <class R> void takeUpdate(const StepContext &c, Persistent<R> &old, const UpdatedGather &u, Persistent<R> &successor) {
    successor.trace = std::move(old.trace);
    successor.traceChanges = u.applyTo(successor.trace);
    successor.born = fromStrata(old.born, successor.trace.strata, recordFrame(old.born), old.at, c);
}

/// The dark floor of docs/algorithms.md §1.3 over the born values of the records `which`: 1e-3 x their mean magnitude,
/// at least 1e-12; records of non-finite magnitude are left out (one NaN or Inf would poison every change it divides).
template <class R> double darkFloor(const std::vector<Persistent<R>> &records, const std::vector<size_t> &which, TauKind tau) {
    double total = 0.0;
    size_t count = 0;
    for (size_t i : which) {
        const double m = magnitude(records[i].born, tau);
        if (!std::isfinite(m)) continue;
        total += m;
        ++count;
    }
    return std::max(1e-3 * total / double(std::max<size_t>(1, count)), 1e-12);
}

/// docs/algorithms.md §1.9: a followed life holds at frame t while its update's change c from its birth value (the
/// temporal weight of §1.2 on the change measured instead of predicted), and the staleness of the indirect light its
/// kept hits reflect, stay within a^t; the next update comes when the rate they grew at since birth would take them
/// half way to a^t (at the next frame at the latest).
template <class R> bool keepsFollowing(Persistent<R> &p, const Followed<R> &u, const StepContext &c, double floor) {
    const double a = c.job.temporal.accuracy, d = std::max(change(p.born, u.value, c.job.temporal.tau, floor), u.gather.staleness);
    if (!(d <= a)) return false; // NaN too
    const double rate = d / double(c.frame - p.t0);
    p.checkAt = c.frame + (rate > 0.0 ? std::max(1, int(std::min(0.5 * (a - d) / rate, 1e6))) : 1);
    return true;
}

/// Seed salt of end values (docs/algorithms.md §1.8), apart from the replacement gathered at the same pixel a frame later.
constexpr uint64_t kEndSalt = 0x9e3779b97f4a7c15ull;

/// The record's value at t + 1 estimated from its gather at t (docs/algorithms.md §1.5), at its birth pose.
template <class R> R predicted(const StepContext &c, const StepContext &next, const Persistent<R> &p, size_t index, RayCounters &rays) {
    const Scene &scene = c.accel.scene();
    const GatherTrace &tr = p.trace;
    const Frame frame = recordFrame(p.born);
    const Similarity step = p.moves ? objectStep(scene, p.at.object, c.frame) : Similarity();
    const Point3f pNext = step.point(p.at.p);
    std::vector<MovedStratum> content = moveGather(scene, tr, c.frame);
    if (c.job.lightsMove)
        for (size_t i = 0; i < content.size(); ++i)
            if (content[i].hit) content[i].radiance = reshaded(c, next, tr.hits[i], content[i].next, p.at.p, pNext, tr.strata.radiance[i], index, i, rays);
    const HemisphereStrata h = reprojectStrata(tr.strata.layout(), content, pNext, movedFrame(frame, step), p.at.footprint);
    RecordPlacement atNext = p.at;
    atNext.p = pNext;
    atNext.n = step.normal(p.at.n);
    const R est = fromStrata(p.born, h, movedFrame(frame, step), atNext, next);
    return p.moves ? moved(est, step.inverse()) : est;
}

} // namespace

template <class R> Similarity Store<R>::toFrame(const Scene &scene, const Persistent<R> &p, int t) const {
    return p.moves ? pose(scene, p.at.object, t) * p.bornPose.inverse() : Similarity();
}

template <class R> R Store<R>::valueAt(const Scene &scene, const Persistent<R> &p, int t, TemporalMode mode) const {
    R v = p.born;
    if (mode == TemporalMode::Extrapolated && p.estimate) v = blend(p.born, *p.estimate, float(t - p.t0));
    if (mode == TemporalMode::Interpolated && p.end) {
        // docs/algorithms.md §1.8: a life a detected change ended is a piece of its own, from born at t0 to end at t0 + n - 1.
        v = p.n > 1 ? blend(p.born, *p.end, float(t - p.t0) / float(p.n - 1)) : p.born;
    } else if (mode == TemporalMode::Interpolated && p.successor >= 0) {
        const Persistent<R> &s = *find(p.successor);
        const R next = s.moves ? moved(s.born, p.bornPose * s.bornPose.inverse()) : s.born;
        v = blend(p.born, next, float(t - p.t0) / float(p.n));
    }
    const typename Persistent<R>::Radii radii = p.radiiAt(t); // neighbour clamping up to frame t, not later (§1.6)
    v.radius = radii.radius;
    v.unclampedRadius = radii.unclampedRadius;
    return p.moves ? moved(v, toFrame(scene, p, t)) : v;
}

template <class R> void Store<R>::expire(const StepContext &c, TemporalFrameStats &stats) {
    const Timer timer;
    const RayTimes embree0 = RayTiming::totals();
    dropTraces(c.frame); // the lives that ended at t - 1 kept theirs for that frame's journal entry
    const Scene &scene = c.accel.scene();
    // The lives that end here, and the followed ones alive here since an earlier frame: their update decides (§1.9).
    std::vector<size_t> due;
    for (size_t i = 0; i < records.size(); ++i) {
        const Persistent<R> &p = records[i];
        if (p.endsAt(c.frame) || (p.followed && p.aliveAt(c.frame) && p.t0 < c.frame && c.frame >= p.checkAt)) due.push_back(i);
    }
    const double floor = darkFloor(records, due, c.job.temporal.tau); // §1.9: over the records whose change is measured here
    std::vector<std::optional<Followed<R>>> updates(due.size());
    std::vector<RayCounters> rays(due.size());
    tbb::parallel_for(size_t(0), due.size(), [&](size_t k) {
        const Persistent<R> &p = records[due[k]];
        if (p.followed) updates[k] = followTo(c, p, rays[k]);
    });
    std::vector<uint8_t> seen(due.size(), 0);
    for (size_t k = 0; k < due.size(); ++k) {
        Persistent<R> &p = records[due[k]];
        stats.cache.recordRays += rays[k];
        rays[k] = RayCounters();
        if (updates[k]) {
            stats.strataRetraced += updates[k]->gather.retraced;
            stats.strataReshaded += updates[k]->gather.reshaded;
        }
        if (!p.endsAt(c.frame)) {
            // docs/algorithms.md §1.9: a followed life holds while its update stays within a^t of its birth value.
            if (keepsFollowing(p, *updates[k], c, floor)) {
                updates[k].reset(); // its life goes on: the update is not kept
                continue;
            }
            p.n = c.frame - p.t0;
            ++stats.followEnded;
        }
        ++stats.expired;
        seen[k] = stillSeen(c, positionAt(scene, p, c.frame), stats.cache.recordRays);
    }
    std::vector<Persistent<R>> fresh(due.size());
    std::vector<uint8_t> byUpdate(due.size(), 0);
    tbb::parallel_for(size_t(0), due.size(), [&](size_t k) {
        if (!seen[k]) return;
        Persistent<R> &old = records[due[k]];
        const Similarity d = toFrame(scene, old, c.frame);
        Persistent<R> &p = fresh[k];
        p.at = carried(old.at, d);
        p.moves = old.moves;
        p.followed = follows(c, p);
        p.checkAt = c.frame + 1;
        p.bornPose = old.moves ? pose(scene, old.at.object, c.frame) : Similarity();
        p.t0 = c.frame;
        p.pixel = old.pixel;
        if (updates[k] && updates[k]->gather.staleness <= c.job.temporal.accuracy) {
            takeUpdate(c, old, updates[k]->gather, p);
            byUpdate[k] = 1;
            return;
        }
        PCG32 rng = recordRng(c.job.render, c.frame, old.pixel);
        p.born = gatherAt(old.born, p.at, movedFrame(recordFrame(old.born), d), c, rng, rays[k], &p.trace);
    });
    for (size_t k = 0; k < due.size(); ++k) {
        stats.cache.recordRays += rays[k];
        if (!seen[k]) continue; // a life that goes on, or one whose point is no longer seen
        Persistent<R> &old = records[due[k]];
        if (!finiteValue(fresh[k].born)) { // rejected where it is made: the old record's life ends without a successor
            ++stats.cache.rejectedRecords;
            continue;
        }
        stats.updated += byUpdate[k];
        old.successor = int(made);
        add(std::move(fresh[k]));
        ++stats.replaced;
        ++stats.created;
    }
    stats.secondsFollow += timer.seconds();
    stats.embreeSecondsFollow += (RayTiming::totals() - embree0).seconds;
}

template <class R> size_t Store<R>::add(Persistent<R> &&p) {
    p.id = made++;
    records.push_back(std::move(p));
    return records.size() - 1;
}

template <class R> const Persistent<R> *Store<R>::find(int64_t id) const {
    const auto it = std::lower_bound(records.begin(), records.end(), id, [](const Persistent<R> &p, int64_t i) { return int64_t(p.id) < i; });
    return it != records.end() && int64_t(it->id) == id ? &*it : nullptr;
}

template <class R> int Store<R>::settledBefore(int t) const {
    int first = t + 1;
    for (const Persistent<R> &p : records)
        if (!p.end && !p.endedBefore(t)) first = std::min(first, p.t0); // its successor comes at t + 1 or later
    return first;
}

template <class R> void Store<R>::retire(int t) {
    records.erase(std::remove_if(records.begin(), records.end(), [t](const Persistent<R> &p) { return p.endedBefore(t); }), records.end());
}

template <class R> void Store<R>::dropTraces(int t) {
    for (Persistent<R> &p : records) {
        p.traceChanges.reset();
        if (t == kNever || (!p.aliveAt(t) && !p.endsAt(t))) p.trace = GatherTrace();
    }
}

template <class R> void Store<R>::fill(const StepContext &c, FrameCaches &caches, TemporalMode mode, std::vector<size_t> &ids) const {
    const Scene &scene = c.accel.scene();
    ids.clear();
    for (size_t i = 0; i < records.size(); ++i) {
        const Persistent<R> &p = records[i];
        if (!p.aliveAt(c.frame)) continue;
        // Replacements made this frame are clamped against their neighbours like any new record.
        cacheOf(caches, (R *)nullptr).insert(valueAt(scene, p, c.frame, mode), p.t0 == c.frame);
        ids.push_back(i);
    }
}

template <class R> void Store<R>::census(int t, TemporalFrameStats &stats) const {
    TemporalFrameStats::Held &held = heldOf(stats, (const R *)nullptr);
    held.records = records.size();
    for (const Persistent<R> &p : records) held.bytes += p.bytes();
    for (const Persistent<R> &p : records) {
        if (!p.aliveAt(t)) continue;
        ++stats.alive;
        if (p.n == kNever) ++stats.neverExpire;
        else ++stats.lifespanHistogram[size_t(std::min(p.n, int(stats.lifespanHistogram.size())) - 1)];
    }
}

template <class R>
void Store<R>::adopt(const StepContext &c, FrameCaches &caches, PlacedRecords &placed, bool radianceKind, std::vector<size_t> &ids,
                     TemporalFrameStats &stats) {
    const Scene &scene = c.accel.scene();
    const auto &cacheRecords = cacheOf(caches, (R *)nullptr).records();
    for (PlacedRecord &pr : placed.records) {
        if (pr.radiance != radianceKind) continue;
        Persistent<R> p;
        p.at = pr.at;
        p.pixel = pr.pixel;
        p.moves = scene.objects[pr.at.object].track.animated();
        p.bornPose = p.moves ? pose(scene, pr.at.object, c.frame) : Similarity();
        p.t0 = c.frame;
        p.born = cacheRecords[pr.id];
        p.trace = std::move(pr.trace);
        p.followed = follows(c, p);
        p.checkAt = c.frame + 1;
        if (ids.size() <= pr.id) ids.resize(size_t(pr.id) + 1);
        ids[pr.id] = add(std::move(p));
        ++stats.created;
    }
    for (size_t id = 0; id < ids.size() && id < cacheRecords.size(); ++id) {
        Persistent<R> &p = records[ids[id]];
        const float scale = p.moves ? toFrame(scene, p, c.frame).scale : 1.0f;
        p.setRadii(c.frame, cacheRecords[id].radius / scale, cacheRecords[id].unclampedRadius / scale);
    }
}

template <class R> void Store<R>::detect(const StepContext &c, TemporalFrameStats &stats) {
    const Timer timer;
    const Scene &scene = c.accel.scene();
    std::vector<uint8_t> ends(records.size(), 0);
    std::vector<RayCounters> rays(records.size());
    tbb::parallel_for(size_t(0), records.size(), [&](size_t i) {
        const Persistent<R> &p = records[i];
        if (!p.aliveAt(c.frame)) return;
        const RecordView v = p.moves ? viewAt(p.view, toFrame(scene, p, c.frame)) : p.view;
        ends[i] = c.sources->changed(c.accel, v, p.t0, c.frame, rays[i]);
    });
    std::vector<size_t> cut;
    for (size_t i = 0; i < records.size(); ++i)
        if (ends[i]) cut.push_back(i);
    // Interpolated: each cut life born before this frame ends its piece at its value now, gathered anew (one born now
    // is its own value at the one frame it has).
    std::vector<uint8_t> rejected(cut.size(), 0);
    if (c.job.mode == TemporalMode::Interpolated)
        tbb::parallel_for(size_t(0), cut.size(), [&](size_t k) {
            Persistent<R> &p = records[cut[k]];
            if (p.t0 == c.frame) return;
            const Similarity d = toFrame(scene, p, c.frame);
            std::optional<Followed<R>> u;
            if (p.followed) u = followTo(c, p, rays[cut[k]]); // §1.9: a followed record's value now is its update
            PCG32 rng = recordRng(c.job.render, c.frame, p.pixel ^ kEndSalt);
            const R e = u && u->gather.staleness <= c.job.temporal.accuracy
                            ? updatedValue(c, p, u->gather)
                            : gatherAt(p.born, carried(p.at, d), movedFrame(recordFrame(p.born), d), c, rng, rays[cut[k]], nullptr);
            rejected[k] = !finiteValue(e);
            p.end = rejected[k] ? p.born : p.moves ? moved(e, d.inverse()) : e; // a rejected end value: the piece holds its birth value
        });
    for (uint8_t r : rejected) stats.cache.rejectedRecords += r;
    for (size_t i : cut) records[i].n = c.frame + 1 - records[i].t0;
    for (const RayCounters &r : rays) stats.cache.recordRays += r;
    stats.changeEnded += cut.size();
    stats.secondsChangeDetection += timer.seconds();
}

template <class R> double lifespanFloor(const std::vector<Persistent<R>> &records, int t, TauKind tau) {
    // docs/algorithms.md §1.3: f = max(1e-3 x the mean over the records born at t, 1e-12) keeps dark records finite;
    // born at t, not alive at t: their values are the ones measured at t (carried records hold older light).
    std::vector<size_t> born;
    for (size_t i = 0; i < records.size(); ++i)
        if (records[i].t0 == t) born.push_back(i);
    return darkFloor(records, born, tau);
}

template <class R> void Store<R>::estimate(const StepContext &c, const StepContext *next, TemporalFrameStats &stats) {
    std::vector<size_t> born;
    for (size_t i = 0; i < records.size(); ++i)
        if (records[i].t0 == c.frame) born.push_back(i);
    const double floor = lifespanFloor(records, c.frame, c.job.temporal.tau);
    std::vector<RayCounters> rays(born.size());
    tbb::parallel_for(size_t(0), born.size(), [&](size_t k) {
        Persistent<R> &p = records[born[k]];
        if (c.sources) {
            p.view = recordView(p.trace, recordFrame(p.born), p.at.p, c.accel.bounds());
            p.view.touched = c.sources->touching(p.view, c.frame);
        }
        if (!next || c.job.neverExpire || p.followed) {
            // A followed record needs no prediction: its updates measure its change at every frame (§1.9).
            p.n = c.job.neverExpire ? kNever : c.job.maxLifespan();
        } else {
            const R est = predicted(c, *next, p, born[k], rays[k]);
            p.n = lifespan(change(p.born, est, c.job.temporal.tau, floor), c.job.temporal.accuracy, c.job.maxLifespan());
            // Only extrapolation shades from the estimate; the other modes keep none (a record's worth of memory).
            // A NaN estimate changes by NaN: n = 1, the born value.
            if (c.job.mode == TemporalMode::Extrapolated && finiteValue(est)) p.estimate = est;

        }
        if (!p.followed || !next) p.trace = GatherTrace(); // at the last frame no later one updates it
    });
    for (const RayCounters &r : rays) stats.cache.recordRays += r;
}

template class Store<IrradianceRecord>;
template class Store<RadianceRecord>;
template double lifespanFloor(const std::vector<Persistent<IrradianceRecord>> &, int, TauKind);
template double lifespanFloor(const std::vector<Persistent<RadianceRecord>> &, int, TauKind);

void TemporalSequence::fill(const StepContext &c, FrameCaches &caches, TemporalMode mode) {
    irradiance.fill(c, caches, mode, irradianceIds);
    radiance.fill(c, caches, mode, radianceIds);
}

std::vector<RecordLife> TemporalSequence::lives(const Scene &scene, int t) const {
    std::vector<RecordLife> out;
    auto add = [&](const auto &store, bool rad) {
        for (size_t i = 0; i < store.records.size(); ++i) {
            const auto &p = store.records[i];
            if (p.aliveAt(t)) out.push_back({store.positionAt(scene, p, t), p.n == kNever ? 0 : p.n, rad, p.id, p.at.object, p.moves});
        }
    };
    add(irradiance, false);
    add(radiance, true);
    return out;
}

} // namespace trc
