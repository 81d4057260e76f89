#include "radiance/irradiance/irradiance_gather.h"

#include "core/util/binary_io.h"
#include "radiance/cache/hemisphere.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace trc {

void RecordPlacement::write(BinaryWriter &w) const {
    w.putFixed(p);
    w.putFixed(n);
    w.putFixed(ng);
    w.put(footprint);
    w.put(object);
}

RecordPlacement RecordPlacement::read(BinaryReader &in, size_t objects) {
    RecordPlacement at;
    in.getFixed(at.p);
    in.getFixed(at.n);
    in.getFixed(at.ng);
    in.get(at.footprint);
    in.get(at.object);
    if (at.object >= objects) in.fail("a record on object " + std::to_string(at.object) + " of a scene with " + std::to_string(objects));
    return at;
}

void writeHit(BinaryWriter &w, const Hit &h) {
    w.put(h.t);
    w.putFixed(h.p);
    w.putFixed(h.ng);
    w.putFixed(h.ns);
    w.put(h.object);
    w.put(h.prim);
    w.putFixed(h.uv);
}

Hit readHit(BinaryReader &in, size_t objects) {
    Hit h;
    in.get(h.t);
    in.getFixed(h.p);
    in.getFixed(h.ng);
    in.getFixed(h.ns);
    in.get(h.object);
    in.get(h.prim);
    in.getFixed(h.uv);
    if (std::isfinite(h.t) && h.object >= objects) in.fail("a gather hit on object " + std::to_string(h.object) + " of a scene with " + std::to_string(objects));
    return h;
}

void GatherTrace::write(BinaryWriter &w) const {
    w.put(int32_t(strata.M));
    w.put(int32_t(strata.N));
    w.put(strata.kind);
    for (size_t i = 0; i < strata.dirs.size(); ++i) {
        w.putFixed(strata.dirs[i]);
        w.putFixed(strata.radiance[i]);
        w.put(strata.distance[i]);
        writeHit(w, hits[i]);
        w.putFixed(direct[i]);
        w.putFixed(directTraced[i]);
    }
    w.put(key);
}

/// The most theta rows a checkpoint's gather may have (the SH order's limit, 30, and --hemisphere's, far below).
constexpr int kMaxStrataRows = 1024;

GatherTrace GatherTrace::read(BinaryReader &in, size_t objects) {
    GatherTrace g;
    const int M = in.get<int32_t>(), N = in.get<int32_t>();
    const StrataKind kind = in.get<StrataKind>();
    if (M < 0 || N < 0 || M > kMaxStrataRows || N > 4 * kMaxStrataRows) in.fail("a gather trace of " + std::to_string(M) + " x " + std::to_string(N) + " strata");
    g.strata = HemisphereStrata(M, N, kind);
    g.hits.resize(g.strata.dirs.size());
    g.direct.resize(g.strata.dirs.size());
    g.directTraced.resize(g.strata.dirs.size());
    for (size_t i = 0; i < g.strata.dirs.size(); ++i) {
        in.getFixed(g.strata.dirs[i]);
        in.getFixed(g.strata.radiance[i]);
        in.get(g.strata.distance[i]);
        g.hits[i] = readHit(in, objects);
        in.getFixed(g.direct[i]);
        in.getFixed(g.directTraced[i]);
    }
    in.get(g.key);
    return g;
}

PCG32 stratumRng(uint64_t key, size_t i, StratumStream stream) {
    const uint64_t k = mix64(key ^ mix64((uint64_t(i) << 1) | uint64_t(stream)));
    return PCG32(k, mix64(k));
}

/// A stratum's distance: its hit's, floored at the footprint. Distances below one pixel footprint are below what the
/// cache can resolve (and a hit at t = 0 in a concave corner would make the gradients divide by zero).
static float stratumDistance(const Hit &hit, const RecordPlacement &at) { return std::max(hit.t, at.footprint); }

// One jittered ray per stratum (docs/algorithms.md §3.1, 3.2): radiance leaving the hit toward p (emission excluded),
// distance floored at the footprint, nothing below the geometric surface.
StratumSample traceStratum(const GatherContext &g, const RecordPlacement &at, const Point3f &origin, const Vector3f &d, uint64_t key, size_t i, RayCounters &rays) {
    StratumSample out;
    if (d.dot(at.ng) <= 0.0f) return out; // below the geometric surface: no light
    const Ray ray(origin, d);
    ++rays.indirect;
    Hit hit;
    if (!g.accel.intersect(ray, hit)) return out;
    out.distance = stratumDistance(hit, at);
    out.hit = hit;
    PCG32 rng = stratumRng(key, i, StratumStream::Path);
    FirstDirect first{stratumRng(key, i, StratumStream::Direct)};
    out.radiance = radianceFromHit(g.accel, g.emitters, g.settings.pathTracing, ray, hit, false, rng, rays, &first);
    out.direct = first.value;
    return out;
}

std::vector<StratumSample> traceStrata(const GatherContext &g, const RecordPlacement &at, const Point3f &origin, const std::vector<StratumRay> &strata,
                                       uint64_t key, RayCounters &rays) {
    std::vector<StratumSample> out(strata.size());
    if (g.settings.pathTracing.batching == PathBatching::Single) {
        for (size_t j = 0; j < strata.size(); ++j) out[j] = traceStratum(g, at, origin, strata[j].d, key, strata[j].index, rays);
        return out;
    }
    // The strata above the geometric surface (the others get no light), traced together: one origin, so the first
    // packets are coherent; each stratum's path draws from its own streams, as traceStratum's.
    std::vector<size_t> traced;
    std::vector<Ray> gatherRays;
    for (size_t j = 0; j < strata.size(); ++j)
        if (strata[j].d.dot(at.ng) > 0.0f) {
            traced.push_back(j);
            gatherRays.emplace_back(origin, strata[j].d);
        }
    const size_t n = gatherRays.size();
    rays.indirect += n;
    std::vector<Hit> hits(n);
    SampleBatch batch;
    batch.found.assign(n, 0);
    g.accel.intersect(gatherRays.data(), n, hits.data(), batch.found.data());
    for (size_t k = 0; k < n; ++k) {
        const size_t i = strata[traced[k]].index;
        batch.points.push_back(batch.found[k] ? makeShadingPoint(g.accel.scene(), hits[k], -gatherRays[k].d) : ShadingPoint());
        batch.rngs.push_back(stratumRng(key, i, StratumStream::Path));
        batch.firsts.push_back({stratumRng(key, i, StratumStream::Direct)});
    }
    std::vector<Color3f> L(n);
    radianceBatch(g.accel, g.emitters, g.settings.pathTracing, false, batch, L.data(), rays);
    for (size_t k = 0; k < n; ++k) {
        if (!batch.found[k]) continue;
        StratumSample &o = out[traced[k]];
        o.radiance = L[k];
        o.distance = stratumDistance(hits[k], at);
        o.hit = hits[k];
        o.direct = batch.firsts[k].value;
    }
    return out;
}

void gatherStrata(const GatherContext &g, const RecordPlacement &at, const Frame &frame, HemisphereStrata &h, PCG32 &rng, RayCounters &rays,
                  GatherTrace *trace) {
    stratifiedDirections(h, rng);
    const uint64_t key = (uint64_t(rng.nextUInt()) << 32) | rng.nextUInt();
    if (trace) {
        trace->hits.assign(h.dirs.size(), Hit{std::numeric_limits<float>::infinity()});
        trace->direct.assign(h.dirs.size(), Color3f::Zero());
        trace->directTraced.assign(h.dirs.size(), Color3f::Zero());
        trace->key = key;
    }
    std::vector<StratumRay> strata;
    for (size_t i = 0; i < h.dirs.size(); ++i) strata.push_back({i, frame.toWorld(h.dirs[i])});
    const std::vector<StratumSample> samples = traceStrata(g, at, offsetRayOrigin(at.p, at.ng, g.accel.sceneScale()), strata, key, rays);
    for (size_t i = 0; i < h.dirs.size(); ++i) {
        const StratumSample &s = samples[i];
        h.radiance[i] = s.radiance;
        h.distance[i] = s.distance;
        if (trace) {
            trace->hits[i] = s.hit;
            trace->direct[i] = trace->directTraced[i] = s.direct;
        }
    }
}

IrradianceRecord computeIrradianceRecord(const GatherContext &g, const RecordPlacement &at, PCG32 &rng, RayCounters &rays, GatherTrace *trace) {
    HemisphereStrata h(g.settings.hemisphere, phiDivisions(g.settings.hemisphere));
    const Frame frame(at.n);
    gatherStrata(g, at, frame, h, rng, rays, trace);
    if (trace) trace->strata = h;
    return irradianceRecordFromStrata(h, frame, at, g.settings, sceneExtent(g.accel));
}

// E = (pi/MN) sum L_jk and the Ward-Heckbert gradients (docs/algorithms.md §3.1, 3.3), then the radius rules (§3.5).
IrradianceRecord irradianceRecordFromStrata(const HemisphereStrata &h, const Frame &frame, const RecordPlacement &at, const GatherSettings &settings,
                                            float sceneExtent) {
    const HemisphereEstimate est = estimateHemisphere(h);
    IrradianceRecord r;
    r.p = at.p;
    r.n = at.n;
    r.E = est.E;
    r.harmonicMeanDistance = est.harmonicMeanDistance;
    r.minHitDistance = est.minHitDistance;
    Matrix3f toWorld;
    toWorld << frame.s, frame.t, frame.n;
    r.rotationalGradient = toWorld * est.rotationalGradient;
    r.translationalGradient = toWorld * est.translationalGradient;
    const Color3f gradNorm(r.translationalGradient.col(0).norm(), r.translationalGradient.col(1).norm(), r.translationalGradient.col(2).norm());
    r.translationalGradient *= setRecordRadius(r, r.E, gradNorm, at.footprint, settings, sceneExtent);
    return r;
}

float sceneExtent(const Accel &accel) { return accel.bounds().isEmpty() ? 1.0f : Vector3f(accel.bounds().sizes()).maxCoeff(); }

float setRecordRadius(RecordSupport &r, const Color3f &E, const Color3f &gradientNorm, float footprint, const GatherSettings &settings, float sceneExtent) {
    // docs/algorithms.md §3.5. Screen-space limits (Tabellion & Lamorlette 2004 in pixel units; Mitsuba's 3 and 20
    // footprints), within [0.005, 0.32] x the scene's extent; R from half the minimum hit distance.
    r.rMax = std::max(0.005f * sceneExtent, std::min(settings.maxSpacing * footprint, 0.32f * sceneExtent));
    r.rMin = std::min(settings.minSpacing * footprint, r.rMax);
    float R = std::min(0.5f * r.minHitDistance, 0.32f * sceneExtent);
    // Gradient limiting (as Mitsuba, credited to Krivanek et al.; reconstructed, docs/algorithms.md §3.5):
    // R <= E / |grad_t E| per channel.
    for (int c = 0; c < 3; ++c)
        if (gradientNorm[c] > 0.0f && E[c] > 0.0f) R = std::min(R, E[c] / gradientNorm[c]);
    r.unclampedRadius = R;
    r.radius = clampRadius(r);
    // A radius clamped up would extrapolate the gradient too far: damp it by R / R_min (docs/algorithms.md §3.5).
    return R < r.rMin && r.rMin > 0.0f ? R / r.rMin : 1.0f;
}

} // namespace trc
