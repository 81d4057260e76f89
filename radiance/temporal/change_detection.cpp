#include "radiance/temporal/change_detection.h"

#include "core/util/binary_io.h"

#include <cmath>

namespace trc {

namespace {

void putBox(BinaryWriter &w, const Box3f &b) {
    for (int i = 0; i < 3; ++i) w.put(b.min()[i]);
    for (int i = 0; i < 3; ++i) w.put(b.max()[i]);
}

Box3f getBox(BinaryReader &in) {
    Box3f b;
    for (int i = 0; i < 3; ++i) in.get(b.min()[i]);
    for (int i = 0; i < 3; ++i) in.get(b.max()[i]);
    return b;
}

/// The distance from p along unit d to where it leaves box b (p inside b): a miss seen as far as the scene goes.
float exitDistance(const Box3f &b, const Point3f &p, const Vector3f &d) {
    float t = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 3; ++i)
        if (d[i] != 0.0f) t = std::min(t, std::max((b.min()[i] - p[i]) / d[i], (b.max()[i] - p[i]) / d[i]));
    return std::isfinite(t) ? std::max(t, 0.0f) : 0.0f;
}

} // namespace

// Whether box b meets the convex hull of boxes h and l, which is the union over s in [0, 1] of the boxes
// (1 - s) h + s l: per axis, both of b's overlap conditions are linear in s, and the s they allow must meet.
bool meetsHull(const Box3f &b, const Box3f &h, const Box3f &l) {
    float lo = 0.0f, hi = 1.0f;
    // a + s (c - a) <= bound (below) or >= bound (above), for s in [lo, hi].
    auto clip = [&](float a, float c, float bound, bool below) {
        const float d = c - a, room = bound - a;
        if (d == 0.0f) {
            if (below ? room < 0.0f : room > 0.0f) hi = -1.0f;
        } else if ((d > 0.0f) == below) {
            hi = std::min(hi, room / d);
        } else {
            lo = std::max(lo, room / d);
        }
    };
    for (int i = 0; i < 3; ++i) {
        clip(h.min()[i], l.min()[i], b.max()[i], true);  // the hull slice's min below b's max
        clip(h.max()[i], l.max()[i], b.min()[i], false); // its max above b's min
    }
    return lo <= hi;
}

namespace {

/// An object's model-space bounds.
Box3f modelBounds(const Object &o) {
    Box3f b;
    if (o.isSphere) {
        b.extend(o.sphere.center - Vector3f::Constant(o.sphere.radius));
        b.extend(o.sphere.center + Vector3f::Constant(o.sphere.radius));
    } else {
        for (const Point3f &p : o.mesh.positions) b.extend(p);
    }
    return b;
}

bool emits(const Scene &scene, const Object &o) {
    if (o.isSphere) return scene.materials[size_t(o.material)].isEmitter();
    for (int m : o.mesh.triangleMaterial)
        if (scene.materials[size_t(m)].isEmitter()) return true;
    return false;
}

/// A source's motion over step t -> t + 1, as change detection compares it.
struct StepMotion {
    float rate = 0.0f;                       ///< how far a point of its bounds can travel: 0 at rest
    Vector3f heading = Vector3f::Zero();     ///< the direction of its translation (zero where it does not translate)
};

/// The motion over step t -> t + 1 of a source whose model bounds reach `radius` from its origin: the rate bounds the
/// travel of a point by translation + rotation angle x reach + scale change x reach.
StepMotion stepMotion(const TransformTrack &track, int t, float radius) {
    const Similarity a = track.eval(float(t)), b = track.eval(float(t + 1));
    if (a == b) return {};
    const Vector3f d = b.translate - a.translate;
    const float reach = radius * std::max(a.scale, b.scale);
    const float rate = d.norm() + a.rotation.angularDistance(b.rotation) * reach + std::abs(b.scale - a.scale) * radius;
    return {std::max(rate, std::numeric_limits<float>::min()), d.norm() > 0.0f ? Vector3f(d.normalized()) : Vector3f::Zero()};
}

/// Two steps move alike for tau (docs/algorithms.md §1.8): both at rest, or both moving at rates within a factor of 2
/// and, where both translate, headings within 30 degrees. A start, a stop, a jump or a turn is not: the light's path
/// bends there, and a node of the interpolated chain belongs there.
bool alike(const StepMotion &a, const StepMotion &b) {
    if (a.rate == 0.0f || b.rate == 0.0f) return a.rate == b.rate;
    const bool turns = a.heading != Vector3f::Zero() && b.heading != Vector3f::Zero() && a.heading.dot(b.heading) < std::cos(float(M_PI) / 6.0f);
    return !turns && std::max(a.rate, b.rate) <= 2.0f * std::min(a.rate, b.rate);
}

} // namespace

void RecordView::write(BinaryWriter &w) const {
    putBox(w, view);
    putBox(w, hits);
    w.put(uint64_t(samples.size()));
    for (const Point3f &p : samples)
        for (int i = 0; i < 3; ++i) w.put(p[i]);
    w.put(touched);
}

RecordView RecordView::read(BinaryReader &in) {
    RecordView v;
    v.view = getBox(in);
    v.hits = getBox(in);
    const size_t n = in.count(12);
    if (n > kViewSamples) in.fail("a record view with " + std::to_string(n) + " sample hits");
    v.samples.resize(n);
    for (Point3f &p : v.samples)
        for (int i = 0; i < 3; ++i) in.get(p[i]);
    in.get(v.touched);
    return v;
}

RecordView recordView(const GatherTrace &trace, const Frame &frame, const Point3f &p, const Box3f &scene) {
    RecordView v;
    v.view.extend(p);
    std::vector<size_t> hit;
    for (size_t i = 0; i < trace.hits.size(); ++i) {
        if (std::isfinite(trace.hits[i].t)) {
            v.view.extend(trace.hits[i].p);
            v.hits.extend(trace.hits[i].p);
            hit.push_back(i);
        } else {
            const Vector3f d = frame.toWorld(trace.strata.dirs[i]);
            v.view.extend(p + exitDistance(scene, p, d) * d);
        }
    }
    // Sample hits evenly over the strata that hit (strata are in (theta, phi) order, so these spread over the hemisphere).
    const size_t n = std::min(kViewSamples, hit.size());
    for (size_t k = 0; k < n; ++k) {
        const Point3f &h = trace.hits[hit[k * hit.size() / n]].p;
        v.samples.push_back(h + kSamplePull * (p - h));
    }
    return v;
}

Box3f movedBox(const Box3f &b, const Similarity &d) {
    Box3f out;
    if (b.isEmpty()) return out;
    for (int c = 0; c < 8; ++c) out.extend(d.point(b.corner(Box3f::CornerType(c))));
    return out;
}

RecordView viewAt(const RecordView &v, const Similarity &d) {
    RecordView out = v;
    out.view.extend(movedBox(v.view, d));
    out.hits.extend(movedBox(v.hits, d));
    return out;
}

ChangeSources::ChangeSources(const Scene &scene, int first, int last) : first_(first), last_(std::max(first, last)) {
    const int frames = last_ - first_ + 2; // bounds at first..last + 1
    std::vector<std::pair<const TransformTrack *, Box3f>> lights; // every emitter, for the hits' shadow rays
    // reach: at least how far from its origin the source's motion acts (a spot's turn sweeps its light over the scene).
    auto add = [&](const TransformTrack &track, const Box3f &model, bool emitter, int object, float reach = 0.0f) {
        Source s;
        s.emitter = emitter;
        s.object = object;
        if (emitter) s.light = lights.size() - 1;
        for (int t = first_; t < first_ + frames; ++t) s.bounds.push_back(movedBox(model, track.eval(float(t))));
        const float radius = std::max({model.min().norm(), model.max().norm(), reach});
        uint32_t run = 0;
        StepMotion before;
        for (int t = first_; t <= last_; ++t) {
            const StepMotion m = stepMotion(track, t, radius);
            if (t > first_ && !alike(m, before)) ++run;
            before = m;
            s.segment.push_back(run);
            s.moves.push_back(m.rate > 0.0f);
        }
        sources_.push_back(std::move(s));
    };
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const Object &o = scene.objects[i];
        const bool e = emits(scene, o);
        if (e) lights.emplace_back(&o.track, modelBounds(o));
        if (o.track.animated()) add(o.track, modelBounds(o), e, int(i));
    }
    // A spot that turns by angle a moves its light by a d over a surface at distance d (docs/algorithms.md §1.8): the
    // scene's size at the first frame bounds d, so a turn counts in its rate (otherwise a spot is taken as a point light).
    Box3f world;
    for (const Object &o : scene.objects) world.extend(movedBox(modelBounds(o), o.track.eval(float(first_))));
    for (const PointLight &l : scene.lights) world.extend(l.track.eval(float(first_)).point(l.position));
    const float sceneSize = world.isEmpty() ? 0.0f : world.diagonal().norm();
    for (const PointLight &l : scene.lights) {
        const Box3f point(l.position, l.position);
        lights.emplace_back(&l.track, point);
        if (l.track.animated()) add(l.track, point, true, -1, l.spot ? sceneSize : 0.0f);
    }
    lightCount_ = lights.size();
    for (int t = first_; t < first_ + frames; ++t)
        for (const auto &[track, model] : lights) emitterBounds_.push_back(movedBox(model, track->eval(float(t))));
}

std::vector<ChangeSources::Moved> ChangeSources::movedBetween(int s, int t) const {
    std::vector<Moved> out;
    for (size_t k = 0; k < sources_.size(); ++k) {
        bool moved = false;
        for (int f = s; f < t && !moved; ++f) moved = moves(k, f);
        if (!moved) continue;
        out.push_back({sources_[k].object, sources_[k].emitter, bounds(k, s), bounds(k, t)});
    }
    return out;
}

std::vector<Box3f> ChangeSources::emittersAt(int t) const {
    const auto from = emitterBounds_.begin() + std::ptrdiff_t(size_t(t - first_) * lightCount_);
    return std::vector<Box3f>(from, from + std::ptrdiff_t(lightCount_));
}

bool ChangeSources::meetsShadows(size_t k, int t, const Box3f &hits, const Box3f &light) const {
    return meetsHull(bounds(k, t), hits, light) || meetsHull(bounds(k, t + 1), hits, light);
}

uint64_t ChangeSources::touching(const RecordView &v, int t) const {
    uint64_t mask = 0;
    for (size_t k = 0; k < sources_.size(); ++k) {
        if (!moves(k, t)) continue;
        bool meetsView = meets(k, t, v.view);
        // The hits' shadow rays run inside the box of the hits and a light, at t or t + 1.
        for (size_t e = 0; !meetsView && !v.hits.isEmpty() && e < lightCount_; ++e)
            for (int f : {t, t + 1})
                if (e != sources_[k].light) // an emitter's own light is lights()'s
                    meetsView = meetsView || meetsShadows(k, t, v.hits, emitterBounds_[size_t(f - first_) * lightCount_ + e]);
        if (meetsView) mask |= bit(k);
    }
    return mask;
}

bool ChangeSources::lights(const Accel &accel, const RecordView &v, size_t k, int t, RayCounters &rays) const {
    for (int f : {t, t + 1}) {
        const Box3f &b = bounds(k, f);
        std::vector<Point3f> targets{b.center()};
        if ((b.max() - b.min()).squaredNorm() > 0.0f) // not a point light
            for (int c = 0; c < 8; ++c) targets.push_back(b.corner(Box3f::CornerType(c)));
        for (const Point3f &s : v.samples)
            for (const Point3f &q : targets) {
                const Vector3f d = q - s;
                const float len = d.norm();
                if (!(len > 0.0f)) return true; // a sample on the light itself
                ++rays.shadow;
                Hit h;
                Ray r(s, d / len, len * (1.0f - 1e-3f));
                if (!accel.intersect(r, h) || int(h.object) == sources_[k].object) return true;
            }
    }
    return false;
}

bool ChangeSources::changed(const Accel &accel, const RecordView &v, int t0, int t, RayCounters &rays) const {
    const uint64_t now = touching(v, t);
    if (t == t0) return t > first_ && (now & ~touching(v, t - 1)) != 0;
    if (now != v.touched) return true;
    for (size_t k = 0; k < sources_.size(); ++k) {
        if ((now & bit(k)) && motionChanged(k, t0, t)) return true;
        if (sources_[k].emitter && motionStartsAt(k, t) && motionChanged(k, t0, t) && lights(accel, v, k, t, rays)) return true;
    }
    return false;
}

} // namespace trc
