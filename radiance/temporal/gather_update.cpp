#include "radiance/temporal/gather_update.h"

#include "core/util/math.h"

#include <cmath>

namespace trc {

namespace {

/// Whether the segment from o along unit d, up to tMax (infinity: the whole ray), meets box b (the slab test).
bool segmentMeets(const Point3f &o, const Vector3f &d, float tMax, const Box3f &b) {
    if (b.isEmpty()) return false;
    float lo = 0.0f, hi = tMax;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0f) {
            if (o[a] < b.min()[a] || o[a] > b.max()[a]) return false;
            continue;
        }
        float t0 = (b.min()[a] - o[a]) / d[a], t1 = (b.max()[a] - o[a]) / d[a];
        if (t0 > t1) std::swap(t0, t1);
        lo = std::max(lo, t0);
        hi = std::min(hi, t1);
        if (lo > hi) return false;
    }
    return true;
}

} // namespace

StratumUpdate stratumUpdate(const GatherTrace &born, const Frame &frame, const Point3f &origin, size_t i, const std::vector<ChangeSources::Moved> &moved,
                            const EmitterBounds &emitters) {
    const Hit &h = born.hits[i];
    const bool hit = std::isfinite(h.t);
    const Vector3f d = frame.toWorld(born.strata.dirs[i]);
    bool reshade = false;
    for (const ChangeSources::Moved &m : moved) {
        // docs/algorithms.md §1.9: the ray's first hit at t differs from its hit at s only where that hit sits on a moved
        // object or a moved source is in front of it at t (where it was in between does not matter).
        if (hit && m.object >= 0 && h.object == uint32_t(m.object)) return StratumUpdate::Retrace;
        if (segmentMeets(origin, d, hit ? h.t : std::numeric_limits<float>::infinity(), m.now)) return StratumUpdate::Retrace;
        if (!hit) continue;
        // The hit's direct light changes where a light moved, or where a moved occluder, at s or at t, meets the hull
        // of the hit and an emitter there (where its shadow rays ran, or run).
        if (m.emitter) reshade = true;
        const Box3f at(h.p, h.p);
        for (size_t e = 0; !reshade && e < emitters.now.size(); ++e)
            reshade = meetsHull(m.then, at, emitters.then[e]) || meetsHull(m.now, at, emitters.now[e]);
    }
    return reshade ? StratumUpdate::Reshade : StratumUpdate::Keep;
}

namespace {

/// One stratum of a gather, field by field, as the journal compares them.
struct StratumFields {
    Color3f radiance, direct, directTraced;
    float distance;
    Hit hit;
};

StratumFields fieldsOf(const GatherTrace &g, size_t i) {
    return {g.strata.radiance[i], g.direct[i], g.directTraced[i], g.strata.distance[i], g.hits[i]};
}

bool sameHit(const Hit &a, const Hit &b) {
    return a.t == b.t && a.p == b.p && a.ng == b.ng && a.ns == b.ns && a.object == b.object && a.prim == b.prim && a.uv == b.uv;
}

/// The TraceField bits of stratum b against what it was, a (0: the same).
uint8_t changedFields(const StratumFields &a, const StratumFields &b) {
    const uint8_t fields = uint8_t((a.radiance != b.radiance).any() ? kRadiance : 0) | uint8_t(a.distance != b.distance ? kDistance : 0) |
                           uint8_t(sameHit(a.hit, b.hit) ? 0 : kHit) | uint8_t((a.direct != b.direct).any() ? kDirect : 0) |
                           uint8_t((a.directTraced != b.directTraced).any() ? kDirectTraced : 0);
    const bool reshaded = fields == (kRadiance | kDirect) && (reshadedRadiance(a.radiance, a.direct, b.direct) == b.radiance).all();
    return reshaded ? uint8_t(kReshaded) : fields;
}

} // namespace

std::vector<TraceChange> UpdatedGather::applyTo(GatherTrace &g) const {
    std::vector<TraceChange> out;
    for (const StratumChange &c : changes) {
        const size_t i = c.index;
        const StratumFields before = fieldsOf(g, i);
        g.strata.radiance[i] = c.now.radiance;
        g.strata.distance[i] = c.now.distance;
        g.hits[i] = c.now.hit;
        g.direct[i] = c.now.direct;
        if (c.retraced) g.directTraced[i] = c.now.direct;
        if (const uint8_t fields = changedFields(before, fieldsOf(g, i))) out.push_back({uint32_t(i), fields});
    }
    return out;
}

UpdatedGather updateGather(const GatherContext &g, const ChangeSources &sources, const GatherTrace &born, const RecordPlacement &at, const Frame &frame, int s,
                           int t, RayCounters &rays) {
    UpdatedGather u;
    const std::vector<ChangeSources::Moved> moved = sources.movedBetween(s, t);
    if (moved.empty()) return u;
    const EmitterBounds emitters{sources.emittersAt(s), sources.emittersAt(t)};
    const Point3f origin = offsetRayOrigin(at.p, at.ng, g.accel.sceneScale());
    const PathTracerSettings &pt = g.settings.pathTracing;
    // docs/algorithms.md §1.9: the kept strata's share of indirect light at s, and the change of their direct light.
    double indirectBorn = 0.0, radianceBorn = 0.0, total = 0.0, directBorn = 0.0, directChange = 0.0;
    std::vector<uint8_t> kept(born.hits.size(), 0); // above the surface and kept as it is
    std::vector<StratumRay> retrace;
    for (size_t i = 0; i < born.hits.size(); ++i) {
        directBorn += luminance(born.directTraced[i]);
        const Vector3f d = frame.toWorld(born.strata.dirs[i]);
        if (d.dot(at.ng) <= 0.0f) continue; // below the geometric surface: no light, ever
        const StratumUpdate what = stratumUpdate(born, frame, origin, i, moved, emitters);
        const float L = luminance(born.strata.radiance[i]);
        if (what != StratumUpdate::Retrace) { // a kept hit
            radianceBorn += L;
            indirectBorn += std::max(0.0f, L - luminance(born.direct[i]));
        }
        if (what == StratumUpdate::Keep) {
            kept[i] = 1;
            continue;
        }
        StratumChange c{uint32_t(i), {}, what == StratumUpdate::Retrace};
        if (c.retraced) {
            retrace.push_back({i, d}); // traced below, all together
            ++u.retraced;
        } else {
            // docs/algorithms.md §1.9: L' = L - D + D', D' by the hit's own light samples at frame t.
            const ShadingPoint sp = makeShadingPoint(g.accel.scene(), born.hits[i], -d);
            PCG32 rng = stratumRng(born.key, i, StratumStream::Direct);
            c.now = {born.strata.radiance[i], born.strata.distance[i], born.hits[i], Color3f::Zero()};
            if (!sp.material->isEmitter()) c.now.direct = directLight(g.accel, g.emitters, sp, pt.mis, pt.lightSamples, rng, rays);
            c.now.radiance = reshadedRadiance(born.strata.radiance[i], born.direct[i], c.now.direct);
            ++u.reshaded;
        }
        u.changes.push_back(c);
    }
    const std::vector<StratumSample> traced = traceStrata(g, at, origin, retrace, born.key, rays);
    for (size_t c = 0, j = 0; c < u.changes.size(); ++c)
        if (u.changes[c].retraced) u.changes[c].now = traced[j++];
    // The strata's radiance now, summed in stratum order.
    for (size_t i = 0, c = 0; i < born.hits.size(); ++i) {
        if (kept[i]) total += luminance(born.strata.radiance[i]);
        else if (c < u.changes.size() && u.changes[c].index == i) total += luminance(u.changes[c++].now.radiance);
    }
    // The kept hits' direct light now against when they were traced: the re-shaded ones' from the changes, the others'
    // as the trace holds it (equal once nothing has re-shaded them; else their last re-shade's).
    size_t next = 0;
    for (size_t i = 0; i < born.hits.size(); ++i) {
        while (next < u.changes.size() && u.changes[next].index < i) ++next;
        const bool changed = next < u.changes.size() && u.changes[next].index == i;
        if (changed && u.changes[next].retraced) continue;
        const Color3f &now = changed ? u.changes[next].now.direct : born.direct[i];
        directChange += luminance(now - born.directTraced[i]);
    }
    directChange = std::abs(directChange);
    // staleness = (indirect share of the kept strata at s; 1 where they held no light) x (change of direct light since s,
    // relative to the direct light at s, floored at 1e-3 of the mean stratum radiance now).
    const double floor = 1e-3 * total / double(std::max<size_t>(1, born.hits.size())) + 1e-12;
    const double share = radianceBorn > floor ? indirectBorn / radianceBorn : 1.0;
    u.staleness = share * directChange / (directBorn + floor);
    return u;
}

} // namespace trc
