#include "core/render/path_tracer.h"

namespace trc {

Color3f radianceAt(const Accel &accel, const Emitters &emitters, const PathTracerSettings &settings, const ShadingPoint &at, bool countEmission,
                   PCG32 &rng, RayCounters &rays, FirstDirect *first) {
    const Scene &scene = accel.scene();
    Color3f L = Color3f::Zero(), throughput = Color3f::Ones();
    ShadingPoint sp = at; // the vertex being shaded; at the loop's end the next one
    Ray ray;
    Hit hit;
    if (sp.material->isEmitter()) {
        // Only the first hit counts emission in full; later vertices add it below, MIS-weighted.
        if (countEmission) L += emitted(sp);
        return L;
    }
    for (int depth = 0;; ++depth) {
        if (depth == 0 && first) {
            first->value = directLight(accel, emitters, sp, settings.mis, settings.lightSamples, first->rng, rays);
            L += first->value; // throughput is 1 at the first hit
        } else {
            L += throughput * directLight(accel, emitters, sp, settings.mis, settings.lightSamples, rng, rays);
        }

        // Continue along a BSDF sample. At the last bounce it only looks for emitters (MIS's BSDF half).
        const float uLobe = rng.nextFloat();
        const Point2f u(rng.nextFloat(), rng.nextFloat());
        const BsdfSample bs = sp.bsdf->sample(sp.woLocal, u, uLobe);
        if (!bs.valid()) break;
        const Vector3f wi = sp.frame.toWorld(bs.wi);
        if (wi.dot(sp.ng) <= 0.0f) break;
        const bool lastVertex = depth >= settings.bounces;
        if (lastVertex && !settings.mis) break;
        throughput *= bs.weight;
        ray = Ray(sp.spawnOrigin(wi, accel.sceneScale()), wi);
        ++rays.indirect;
        if (!accel.intersect(ray, hit)) break;

        // The next vertex, shaded once: here for its emission, at the loop's top for what it reflects.
        ShadingPoint next = makeShadingPoint(scene, hit, -wi);
        if (next.material->isEmitter()) {
            if (settings.mis) {
                const float cosLight = next.hit.ng.dot(-wi);
                const float pdfLight = areaToSolidAngle(emitters.pdfArea(hit.object, hit.prim), hit.t * hit.t, cosLight);
                L += throughput * emitted(next) * powerHeuristic(bs.pdf, float(settings.lightSamples) * pdfLight);
            }
            break; // emitters reflect nothing
        }
        if (lastVertex) break;
        if (depth + 1 >= settings.rrDepth) {
            const float q = std::min(0.95f, throughput.maxCoeff());
            if (rng.nextFloat() >= q) break;
            throughput /= q;
        }
        sp = next;
    }
    return L;
}

} // namespace trc
