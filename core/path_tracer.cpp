#include "core/path_tracer.h"

#include "core/sampling.h"

namespace trc {

Color3f tracePath(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, Ray ray, PCG32 &rng,
                  RayCounters &rays) {
    const Scene &scene = accel.scene();
    Color3f L = Color3f::Zero(), throughput = Color3f::Ones();
    ++rays.camera;
    for (int depth = 0;; ++depth) {
        Hit hit;
        if (!accel.intersect(ray, hit)) break;
        const ShadingPoint sp = makeShadingPoint(scene, hit, -ray.d);
        if (sp.material->isEmitter()) {
            // Later vertices see emitters through next-event estimation only.
            if (depth == 0) L += throughput * emitted(sp);
            break;
        }
        L += throughput * directLight(accel, emitters, sp, rng, rays);
        if (depth >= settings.bounces) break;

        // Cosine-weighted continuation: weight = f cos / pdf = f pi.
        const Point2f u(rng.nextFloat(), rng.nextFloat());
        const Vector3f wiL = squareToCosineHemisphere(u);
        const Vector3f wi = sp.frame.toWorld(wiL);
        if (wi.dot(sp.ng) <= 0.0f || wiL.z() <= 0.0f) break;
        throughput *= sp.material->bsdf->eval(wiL, sp.frame.toLocal(sp.wo)) * kPi;
        if (!(throughput > 0.0f).any()) break;
        if (depth + 1 >= std::max(settings.rrDepth, 5)) {
            const float q = std::min(0.95f, throughput.maxCoeff());
            if (rng.nextFloat() >= q) break;
            throughput /= q;
        }
        ray = Ray(sp.spawnOrigin(wi, accel.sceneScale()), wi);
        ++rays.indirect;
    }
    return L;
}

} // namespace trc
