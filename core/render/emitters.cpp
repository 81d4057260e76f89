#include "core/render/emitters.h"

#include "core/util/sampling.h"

#include <algorithm>
#include <cmath>

namespace trc {

/// World-space area of one primitive of an object scaled uniformly by s.
static float worldArea(const Object &obj, uint32_t prim, float s) {
    return s * s * (obj.isSphere ? 4.0f * kPi * obj.sphere.radius * obj.sphere.radius : obj.mesh.area(prim));
}

Emitters::Emitters(const Accel &accel) {
    const Scene &scene = accel.scene();
    std::vector<float> weights;
    // A material's emitted power per unit area: a textured emitter's is its texture's mean, so that its primitives are
    // chosen by it; any positive choice density keeps NEE unbiased. Once per material: the mean reads every texel.
    std::vector<float> power(scene.materials.size(), 0.0f);
    for (size_t m = 0; m < power.size(); ++m) {
        const Material &mat = scene.materials[m];
        if (mat.isEmitter()) power[m] = luminance(mat.emission ? Color3f(mat.radiance * mat.emission->average().head<3>()) : mat.radiance);
    }
    for (uint32_t oi = 0; oi < scene.objects.size(); ++oi) {
        const Object &obj = scene.objects[oi];
        for (uint32_t pi = 0; pi < obj.primitiveCount(); ++pi) {
            const size_t mi = size_t(obj.materialOf(pi));
            if (!(power[mi] > 0.0f)) continue;
            const Material &mat = scene.materials[mi];
            const Accel::Placement &pl = accel.placement(oi);
            Prim pr{oi, pi, obj.isSphere, Point3f::Zero(), Vector3f::Zero(), Vector3f::Zero(), Normal3f::UnitZ(), 0.0f,
                    worldArea(obj, pi, accel.transform(oi).scale), &mat, &obj.mesh, pl.rotation.transpose()};
            if (obj.isSphere) {
                pr.p0 = pl.point(obj.sphere.center);
                pr.radius = obj.sphere.radius * accel.transform(oi).scale;
            } else {
                const Eigen::Vector3i &t = obj.mesh.triangles[pi];
                pr.p0 = pl.point(obj.mesh.positions[t[0]]);
                pr.e1 = pl.point(obj.mesh.positions[t[1]]) - pr.p0;
                pr.e2 = pl.point(obj.mesh.positions[t[2]]) - pr.p0;
                pr.n = pr.e1.cross(pr.e2).normalized();
            }
            prims_.push_back(pr);
            weights.push_back(pr.area * power[mi]);
        }
    }
    double total = 0.0;
    for (float w : weights) total += w;
    double run = 0.0;
    for (size_t i = 0; i < weights.size(); ++i) {
        run += weights[i];
        cdf_.push_back(float(run / total));
        pdfArea_.emplace_back((uint64_t(prims_[i].object) << 32) | prims_[i].prim, float(weights[i] / total) / prims_[i].area);
    }
    if (!cdf_.empty()) cdf_.back() = 1.0f;
    std::sort(pdfArea_.begin(), pdfArea_.end());
    for (const PointLight &l : scene.lights) {
        const Similarity at = l.track.eval(accel.frame());
        PointLightState s;
        s.position = at.point(l.position);
        s.intensity = l.intensity;
        if (l.spot) {
            s.axis = at.vector(l.spot->direction).normalized();
            s.falloff = SpotFalloff(l.spot->beamWidth, l.spot->cutoffAngle);
        }
        points_.push_back(s);
    }
}

SpotFalloff::SpotFalloff(float beamWidth, float cutoffAngle)
    : beam(beamWidth), cutoff(cutoffAngle), cosBeam(std::cos(beamWidth)), cosCutoff(std::cos(cutoffAngle)) {}

float SpotFalloff::operator()(float cosTheta) const {
    // Mitsuba 3's spot emitter, src/emitters/spot.cpp falloff_curve (docs/algorithms.md §8.5); in its order of tests, so that
    // beam == cutoff is a hard edge; clamped at 0 where float rounding would put theta a hair past the cutoff.
    if (!(cosTheta > cosCutoff)) return 0.0f;
    if (cosTheta >= cosBeam) return 1.0f;
    return std::max(0.0f, (cutoff - std::acos(cosTheta)) / (cutoff - beam));
}

EmitterSample Emitters::sampleArea(float u, const Point2f &u2) const {
    EmitterSample es;
    if (prims_.empty()) return es;
    const size_t i = std::min(size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()), prims_.size() - 1);
    const Prim &pr = prims_[i];
    const float select = cdf_[i] - (i > 0 ? cdf_[i - 1] : 0.0f);
    Point2f uv;
    if (pr.sphere) {
        es.n = squareToUniformSphere(u2);
        es.p = pr.p0 + pr.radius * es.n;
        uv = sphereUv(pr.toModel * es.n);
    } else {
        const Point2f b = squareToUniformTriangle(u2);
        es.p = pr.p0 + b.x() * pr.e1 + b.y() * pr.e2;
        es.n = pr.n;
        uv = pr.mesh->uvAt(pr.prim, b.x(), b.y());
    }
    // A cut-away part of an emitter is no surface and emits nothing (docs/algorithms.md §7.8).
    es.radiance = pr.material->cutout && pr.material->cutout->removes(uv) ? Color3f(Color3f::Zero()) : pr.material->radianceAt(uv);
    es.pdfArea = select / pr.area;
    return es;
}

float Emitters::pdfArea(uint32_t object, uint32_t prim) const {
    const uint64_t key = (uint64_t(object) << 32) | prim;
    auto it = std::lower_bound(pdfArea_.begin(), pdfArea_.end(), std::make_pair(key, 0.0f));
    if (it == pdfArea_.end() || it->first != key) return 0.0f;
    return it->second;
}

} // namespace trc
