#include "core/render/shading.h"

#include <optional>

namespace trc {

ShadingPoint makeShadingPoint(const Scene &scene, const Hit &hit, const Vector3f &wo) {
    ShadingPoint sp;
    sp.hit = hit;
    sp.wo = wo;
    sp.materialIndex = size_t(scene.objects[hit.object].materialOf(hit.prim));
    sp.material = &scene.materials[sp.materialIndex];
    sp.bsdf.bind(sp.material->bsdf.get(), sp.material->textured.get(), hit.uv);
    const bool flip = hit.ng.dot(wo) < 0.0f;
    sp.ng = flip ? Normal3f(-hit.ng) : hit.ng;
    // A normal map perturbs the front side's shading normal; the back side sees it mirrored.
    const Normal3f ns = sp.material->normalMap && !hit.dpdu.isZero() ? sp.material->normalMap->apply(hit.uv, hit.ns, hit.dpdu) : hit.ns;
    sp.frame = Frame(flip ? Normal3f(-ns) : ns);
    sp.woLocal = sp.frame.toLocal(wo);
    return sp;
}

Color3f emitted(const ShadingPoint &sp) {
    if (!sp.material->isEmitter()) return Color3f::Zero();
    return sp.hit.ng.dot(sp.wo) > 0.0f ? sp.material->radianceAt(sp.hit.uv) : Color3f::Zero();
}

Color3f ShadingPoint::bsdfCosPdf(const Vector3f &wi, float &pdf) const {
    pdf = 0.0f;
    if (wi.dot(ng) <= 0.0f) return Color3f::Zero();
    const Vector3f wiL = frame.toLocal(wi);
    return bsdf->evalPdf(wiL, woLocal, pdf) * std::max(0.0f, wiL.z());
}

Color3f ShadingPoint::bsdfCos(const Vector3f &wi) const {
    float unused;
    return bsdfCosPdf(wi, unused);
}

/// The shadow ray from sp toward target (offset away from its surface along its normal toward the shading point),
/// a segment of unnormalized direction, t in (0, 1), no square root needed; none when the two points coincide.
static std::optional<Ray> shadowRay(const ShadingPoint &sp, const Point3f &target, float scale) {
    const Point3f o = sp.spawnOrigin(target - sp.hit.p, scale);
    const Vector3f d = target - o;
    if (!(d.squaredNorm() > 0.0f)) return std::nullopt;
    return Ray(o, d, 1.0f - 1e-5f);
}

/// One light-sampling estimate of an area emitter's reflected light, of n taken
/// (Veach 1997 multi-sample MIS: the power heuristic on n pdfLight against pdfBsdf), with its shadow ray.
static std::optional<LightCandidate> areaLightSample(const Accel &accel, const Emitters &emitters, const ShadingPoint &sp, bool mis, int n, PCG32 &rng) {
    const float uSel = rng.nextFloat();
    const Point2f u2(rng.nextFloat(), rng.nextFloat());
    const EmitterSample es = emitters.sampleArea(uSel, u2);
    const Vector3f toLight = es.p - sp.hit.p;
    const float dist2 = toLight.squaredNorm();
    if (!(dist2 > 0.0f && es.pdfArea > 0.0f)) return std::nullopt;
    const Vector3f wi = toLight / std::sqrt(dist2);
    const float cosLight = -es.n.dot(wi);
    float pdfBsdf = 0.0f;
    const Color3f f = cosLight > 0.0f ? sp.bsdfCosPdf(wi, pdfBsdf) : Color3f::Zero();
    if (!(f > 0.0f).any()) return std::nullopt;
    const float pdfLight = areaToSolidAngle(es.pdfArea, dist2, cosLight);
    const float w = mis ? powerHeuristic(float(n) * pdfLight, pdfBsdf) : 1.0f;
    const std::optional<Ray> shadow = shadowRay(sp, offsetRayOrigin(es.p, es.n, accel.sceneScale()), accel.sceneScale());
    if (!shadow) return std::nullopt;
    return LightCandidate{f * es.radiance * (w / (float(n) * pdfLight)), *shadow};
}

void directLightCandidates(const Accel &accel, const Emitters &emitters, const ShadingPoint &sp, bool mis, int lightSamples, PCG32 &rng,
                           std::vector<LightCandidate> &out) {
    if (emitters.hasArea())
        for (int i = 0; i < lightSamples; ++i)
            if (const std::optional<LightCandidate> c = areaLightSample(accel, emitters, sp, mis, lightSamples, rng)) out.push_back(*c);
    for (const PointLightState &pl : emitters.pointLights()) {
        const Vector3f toLight = pl.position - sp.hit.p;
        const float dist2 = toLight.squaredNorm();
        if (!(dist2 > 0.0f)) continue;
        const Vector3f wi = toLight / std::sqrt(dist2);
        const float falloff = pl.toward(-wi); // a spot's cone (docs/algorithms.md §8.5); 1 for a point light
        if (!(falloff > 0.0f)) continue;
        const Color3f f = sp.bsdfCos(wi);
        if (!(f > 0.0f).any()) continue;
        // f cos(theta) I falloff / r^2 (docs/algorithms.md §8.2); a falloff of 1 leaves a point light's value bit for bit.
        if (const std::optional<Ray> shadow = shadowRay(sp, pl.position, accel.sceneScale())) out.push_back({f * pl.intensity * falloff / dist2, *shadow});
    }
}

Color3f directLight(const Accel &accel, const Emitters &emitters, const ShadingPoint &sp, bool mis, int lightSamples, PCG32 &rng, RayCounters &rays) {
    thread_local std::vector<LightCandidate> candidates;
    candidates.clear();
    directLightCandidates(accel, emitters, sp, mis, lightSamples, rng, candidates);
    Color3f L = Color3f::Zero();
    for (const LightCandidate &c : candidates) {
        ++rays.shadow;
        if (!accel.occluded(c.shadow)) L += c.value;
    }
    return L;
}

} // namespace trc
