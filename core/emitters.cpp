#include "core/emitters.h"

#include "core/sampling.h"

#include <algorithm>

namespace trc {

/// World-space area of one primitive of an object scaled uniformly by s.
static float worldArea(const Object &obj, uint32_t prim, float s) {
    return s * s * (obj.isSphere ? 4.0f * kPi * obj.sphere.radius * obj.sphere.radius : obj.mesh.area(prim));
}

Emitters::Emitters(const Accel &accel) : accel_(accel) {
    const Scene &scene = accel.scene();
    std::vector<float> weights;
    for (uint32_t oi = 0; oi < scene.objects.size(); ++oi) {
        const Object &obj = scene.objects[oi];
        for (uint32_t pi = 0; pi < obj.primitiveCount(); ++pi) {
            const Material &mat = scene.materials[size_t(obj.materialOf(pi))];
            if (!mat.isEmitter() || !(luminance(mat.radiance) > 0.0f)) continue;
            const float area = worldArea(obj, pi, accel.transform(oi).scale);
            prims_.push_back({oi, pi, area, mat.radiance});
            weights.push_back(area * luminance(mat.radiance));
        }
    }
    double total = 0.0;
    for (float w : weights) total += w;
    double run = 0.0;
    for (size_t i = 0; i < weights.size(); ++i) {
        run += weights[i];
        cdf_.push_back(float(run / total));
        selectPdf_.emplace_back((uint64_t(prims_[i].object) << 32) | prims_[i].prim, float(weights[i] / total));
    }
    if (!cdf_.empty()) cdf_.back() = 1.0f;
    std::sort(selectPdf_.begin(), selectPdf_.end());
    for (const PointLight &l : scene.lights) points_.push_back({l.track.eval(accel.frame()).point(l.position), l.intensity});
}

EmitterSample Emitters::sampleArea(float u, const Point2f &u2) const {
    EmitterSample es;
    if (prims_.empty()) return es;
    const size_t i = std::min(size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()), prims_.size() - 1);
    const Prim &pr = prims_[i];
    const float select = cdf_[i] - (i > 0 ? cdf_[i - 1] : 0.0f);
    const Object &obj = accel_.scene().objects[pr.object];
    const Similarity &xf = accel_.transform(pr.object);
    if (obj.isSphere) {
        const Vector3f n = squareToUniformSphere(u2);
        es.p = xf.point(obj.sphere.center + obj.sphere.radius * n);
        es.n = xf.normal(n);
    } else {
        const Eigen::Vector3i &t = obj.mesh.triangles[pr.prim];
        const Point2f b = squareToUniformTriangle(u2);
        const Point3f &p0 = obj.mesh.positions[t[0]], &p1 = obj.mesh.positions[t[1]], &p2 = obj.mesh.positions[t[2]];
        es.p = xf.point((1.0f - b.x() - b.y()) * p0 + b.x() * p1 + b.y() * p2);
        es.n = xf.normal((p1 - p0).cross(p2 - p0).normalized());
    }
    es.radiance = pr.radiance;
    es.pdfArea = select / pr.area;
    return es;
}

float Emitters::pdfArea(uint32_t object, uint32_t prim) const {
    const uint64_t key = (uint64_t(object) << 32) | prim;
    auto it = std::lower_bound(selectPdf_.begin(), selectPdf_.end(), std::make_pair(key, 0.0f));
    if (it == selectPdf_.end() || it->first != key) return 0.0f;
    return it->second / worldArea(accel_.scene().objects[object], prim, accel_.transform(object).scale);
}

} // namespace trc
