#include "radiance/modes/shading.h"

#include "core/render/ray_timing.h"
#include "core/util/sampling.h"
#include "core/util/timer.h"

#include <optional>

namespace trc {

namespace {

/// The part of a BSDF whose indirect light one sampled direction estimates.
enum class SampledPart { Diffuse, Glossy, Full };

/// A one-sample path-traced estimate of the indirect light reflected by `part` of the BSDF at sp:
/// the diffuse part by cosine sampling, the others by BSDF sampling (glossy: of the glossy lobe alone).
Color3f sampledIndirect(const FrameContext &c, const ShadingPoint &sp, SampledPart part, PCG32 &rng, RayCounters &rays) {
    const Bsdf &bsdf = *sp.bsdf;
    const Vector3f &woLocal = sp.woLocal;
    Vector3f wiLocal;
    Color3f weight;
    const Point2f u(rng.nextFloat(), rng.nextFloat());
    const float uLobe = rng.nextFloat();
    if (part == SampledPart::Diffuse) {
        wiLocal = squareToCosineHemisphere(u);
        weight = bsdf.diffuseReflectance(); // albedo/pi cos / (cos/pi)
    } else {
        const BsdfSample s = bsdf.sample(woLocal, u, uLobe, part == SampledPart::Glossy ? BsdfLobe::Glossy : BsdfLobe::All);
        if (!s.valid()) return Color3f::Zero();
        wiLocal = s.wi;
        weight = s.weight;
    }
    const Vector3f d = sp.frame.toWorld(wiLocal);
    if (d.dot(sp.ng) <= 0.0f || !(weight > 0.0f).any()) return Color3f::Zero();
    const Ray ray(sp.spawnOrigin(d, c.accel.sceneScale()), d);
    ++rays.indirect;
    Hit hit;
    if (!c.accel.intersect(ray, hit)) return Color3f::Zero();
    return weight * radianceFromHit(c.accel, c.emitters, c.cs.gather.pathTracing, ray, hit, false, rng, rays);
}

/// Times one lookup into its counters.
template <class F> auto timedLookup(CacheLookups &counters, F &&lookup) {
    const Timer t0;
    auto result = lookup();
    counters.seconds += t0.seconds();
    ++counters.lookups;
    counters.recordsUsed += uint64_t(result.records);
    return result;
}

/// A pixel's interpolated indirect term, kept for the pixel's other samples that land on the same surface
/// (--lookups per-pixel; docs/algorithms.md §6.4): the cached term is smooth, and within one pixel the hits
/// and view directions differ by less than a pixel footprint. Sampled terms and fallbacks stay per sample.
struct PixelIndirect {
    /// Normals within about 8 degrees count as the same surface.
    static constexpr float kSameSurfaceCos = 0.99f;
    uint64_t pixel = ~uint64_t(0);
    uint32_t object = 0;
    size_t material = 0;
    Normal3f n = Normal3f::Zero();
    Color3f value = Color3f::Zero();
    /// True when sp, a sample of pixel px, lies on the surface this value was interpolated at.
    bool serves(uint64_t px, const ShadingPoint &sp) const {
        return px == pixel && sp.hit.object == object && sp.materialIndex == material && sp.frame.n.dot(n) > kSameSurfaceCos;
    }
};

/// What one tile of the shading pass keeps: its counters and the current pixel's interpolated term.
struct ShadingTile {
    LookupCounters lookups;
    PixelIndirect memo;
    ShadingTile &operator+=(const ShadingTile &o) {
        lookups += o.lookups;
        return *this;
    }
};

/// The shading pass's indirect term at a camera hit, by the material's plan (docs/algorithms.md §6.4).
struct IndirectShader {
    const FrameContext &c;
    const FrameCaches &caches;

    /// The interpolated term `lookup` gives at sp (nullopt where no record is usable), or the pixel's
    /// earlier one on the same surface with --lookups per-pixel.
    /// A `pointwise` term depends on the point's own BSDF, not only on its surface: no sample shares it.
    template <class Lookup>
    std::optional<Color3f> interpolated(ShadingTile &tile, uint64_t pixel, const ShadingPoint &sp, Lookup &&lookup, bool pointwise = false) const {
        const bool perPixel = c.cs.lookups == LookupRate::PerPixel && !pointwise;
        if (perPixel && tile.memo.serves(pixel, sp)) {
            ++tile.lookups.reused;
            return tile.memo.value;
        }
        const std::optional<Color3f> v = lookup();
        if (perPixel && v) tile.memo = PixelIndirect{pixel, sp.hit.object, sp.materialIndex, sp.frame.n, *v};
        return v;
    }

    /// The irradiance E from the irradiance records; nullopt where none is usable.
    std::optional<Color3f> irradiance(const ShadingPoint &sp, LookupCounters &lookups) const {
        const Interpolation in = timedLookup(lookups.irradiance, [&] { return caches.irradiance.interpolate(sp.hit.p, sp.frame.n); });
        if (in.weightSum > 0.0f) return in.E;
        ++lookups.irradiance.fallbacks;
        return std::nullopt;
    }

    /// sum lambda_lm f_lm(wo) from the radiance records; nullopt where none is usable.
    /// A textured material's point reads the table over roughness with its own GGX (docs/algorithms.md §7.8).
    std::optional<Color3f> radianceTerm(const ShadingPoint &sp, LookupCounters &lookups) const {
        const int order = c.plan.order[sp.materialIndex];
        thread_local std::vector<float> scratch;
        const size_t count = size_t(order) * size_t(order) * 3;
        if (scratch.size() < 2 * count) scratch.resize(2 * count);
        float *local = scratch.data(), *work = scratch.data() + count;
        const RadianceInterpolation in =
            timedLookup(lookups.radiance, [&] { return caches.radiance.interpolate(sp.hit.p, sp.frame, order, local, work, lookups.rotation); });
        if (in.weightSum > 0.0f) {
            // The plan gives radiance records to textured GGX materials only (texturedRadianceCacheable).
            if (sp.material->textured) return outgoingRadiance(local, c.plan.roughness, order, static_cast<const GGX &>(*sp.bsdf), sp.woLocal, work);
            return outgoingRadiance(local, c.plan.tables[sp.materialIndex], sp.woLocal, work);
        }
        ++lookups.radiance.fallbacks;
        return std::nullopt;
    }

    /// The diffuse term albedo/pi E from the irradiance records, else a sampled estimate of it. A pixel's samples share E,
    /// not the term: each takes the albedo of its own point (a texture's texel; docs/algorithms.md §7.8).
    Color3f diffuseTerm(const ShadingPoint &sp, PCG32 &rng, RayCounters &rays, ShadingTile &tile, uint64_t pixel) const {
        const Color3f albedo = sp.bsdf->diffuseReflectance();
        if (!(albedo > 0.0f).any()) return Color3f::Zero();
        const std::optional<Color3f> E = interpolated(tile, pixel, sp, [&] { return irradiance(sp, tile.lookups); });
        return E ? Color3f(albedo * kInvPi * *E) : sampledIndirect(c, sp, SampledPart::Diffuse, rng, rays);
    }

    Color3f operator()(const ShadingPoint &sp, PCG32 &rng, RayCounters &rays, ShadingTile &tile, uint64_t pixel) const {
        LookupCounters &lookups = tile.lookups;
        switch (c.plan.kind[sp.materialIndex]) {
        case CacheKind::Irradiance: ++lookups.samplesIrradiance; return diffuseTerm(sp, rng, rays, tile, pixel);
        case CacheKind::Radiance: {
            ++lookups.samplesRadiance;
            const std::optional<Color3f> v = interpolated(tile, pixel, sp, [&] { return radianceTerm(sp, lookups); }, sp.material->textured != nullptr);
            return v ? *v : sampledIndirect(c, sp, SampledPart::Full, rng, rays);
        }
        case CacheKind::Sampled:
            ++lookups.samplesSampled;
            return diffuseTerm(sp, rng, rays, tile, pixel) + sampledIndirect(c, sp, SampledPart::Glossy, rng, rays);
        }
        return Color3f::Zero();
    }
};

} // namespace

FrameResult shadeFrame(const FrameContext &c, const FrameCaches &caches, ProgressReporter *progress, CacheFrameStats &stats) {
    // Only interpolation. Direct light (and emitters seen directly) as pt with no bounces.
    PathTracerSettings direct = c.rs.pt;
    direct.bounces = 0;
    const bool indirect = c.rs.pt.bounces >= 1;
    const IndirectShader shadeIndirect{c, caches};
    const Timer t1;
    const RayTimes embree1 = RayTiming::totals();
    ShadingTile total;
    FrameResult result = renderImage(c.accel, c.camera, c.frame, c.rs, progress, total,
                                     [&](const ShadingPoint &sp, PCG32 &rng, RayCounters &rays, ShadingTile &tile, uint64_t pixel) {
                                         const Color3f L = radianceAt(c.accel, c.emitters, direct, sp, true, rng, rays);
                                         if (!indirect || sp.material->isEmitter()) return L;
                                         return Color3f(L + shadeIndirect(sp, rng, rays, tile, pixel));
                                     });
    stats.secondsShading = t1.seconds();
    stats.embreeSecondsShading = (RayTiming::totals() - embree1).seconds;
    stats.pixels = uint64_t(c.rs.width) * uint64_t(c.rs.height);
    result.rays += stats.recordRays;
    stats.lookups = total.lookups;
    return result;
}

} // namespace trc
