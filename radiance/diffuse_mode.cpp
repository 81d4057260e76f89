#include "radiance/diffuse_mode.h"

#include "core/camera.h"
#include "core/sampling.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <mutex>
#include <optional>

namespace trc {

namespace {

/// Seed salt that keeps record streams apart from pixel-sample streams.
constexpr uint64_t kRecordSalt = 0x9e3779b97f4a7c15ull;

/// Side of the projection of one pixel onto the surface at distance t, seen at cosine cosView.
float pixelFootprint(const Camera &camera, float t, float cosView) {
    return t * camera.pixelAngle() / std::sqrt(std::max(std::abs(cosView), 0.05f));
}

/// Where a record for the surface seen through image position (px, py) would go, if anywhere.
std::optional<RecordPlacement> placementAt(const Accel &accel, const Camera &camera, float px, float py, RayCounters &rays) {
    const Ray ray = camera.generateRay(px, py);
    ++rays.camera;
    Hit hit;
    if (!accel.intersect(ray, hit)) return std::nullopt;
    const ShadingPoint sp = makeShadingPoint(accel.scene(), hit, -ray.d);
    if (sp.material->isEmitter() || !(sp.material->bsdf->diffuseReflectance() > 0.0f).any()) return std::nullopt;
    return RecordPlacement{hit.p, sp.frame.n, sp.ng, pixelFootprint(camera, hit.t, sp.ng.dot(sp.wo))};
}

double secondsSince(std::chrono::steady_clock::time_point t0) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }

/// One placement pass: pixels on the `spacing` grid (not on the coarser one
/// after the first pass) that lack coverage get a record computed in parallel;
/// the records are then inserted in pixel order, skipping those that the
/// records inserted before them already made redundant.
void placementPass(const Accel &accel, const Emitters &emitters, const Camera &camera, const RenderSettings &rs, const DiffuseModeSettings &ds,
                   int frame, int spacing, bool first, IrradianceCache &cache, CacheFrameStats &stats) {
    std::vector<uint64_t> pixels;
    for (int y = 0; y < rs.height; y += spacing)
        for (int x = 0; x < rs.width; x += spacing)
            if (first || (x % (2 * spacing)) != 0 || (y % (2 * spacing)) != 0) pixels.push_back(uint64_t(y) * uint64_t(rs.width) + uint64_t(x));
    std::vector<std::optional<IrradianceRecord>> candidates(pixels.size());
    std::vector<std::optional<RecordPlacement>> places(pixels.size());
    std::mutex mutex;
    tbb::parallel_for(size_t(0), pixels.size(), [&](size_t i) {
        RayCounters rays;
        const float px = float(pixels[i] % uint64_t(rs.width)) + 0.5f, py = float(pixels[i] / uint64_t(rs.width)) + 0.5f;
        places[i] = placementAt(accel, camera, px, py, rays);
        if (places[i] && cache.interpolate(places[i]->p, places[i]->n).weightSum < ds.cache.minWeight) {
            PCG32 rng = sampleRng(rs.seed ^ kRecordSalt, uint32_t(frame), pixels[i], 0);
            candidates[i] = computeIrradianceRecord(accel, emitters, ds.gather, *places[i], rng, rays);
        }
        std::lock_guard<std::mutex> lock(mutex);
        stats.recordRays += rays;
    });
    for (size_t i = 0; i < pixels.size(); ++i) {
        if (!candidates[i]) continue;
        ++stats.candidatesComputed;
        if (cache.interpolate(places[i]->p, places[i]->n).weightSum >= ds.cache.minWeight) continue;
        cache.insert(*candidates[i]);
        ++stats.recordsCreated;
    }
}

} // namespace

FrameResult renderDiffuseFrame(Accel &accel, int frame, const RenderSettings &rs, const DiffuseModeSettings &ds, ProgressReporter *progress,
                               CacheFrameStats &stats, std::vector<IrradianceRecord> *recordsOut) {
    accel.setFrame(float(frame));
    const Emitters emitters(accel);
    const Camera camera = frameCamera(accel.scene(), frame, rs);
    IrradianceCache cache(accel.bounds(), ds.cache);
    const bool indirect = rs.pt.bounces >= 1;

    const auto t0 = std::chrono::steady_clock::now();
    if (indirect) {
        int spacing = 1;
        while (spacing * 2 <= ds.overtureSpacing) spacing *= 2;
        for (bool first = true; spacing >= 1; spacing /= 2, first = false) placementPass(accel, emitters, camera, rs, ds, frame, spacing, first, cache, stats);
    }
    stats.secondsRecords = secondsSince(t0);

    // Final pass: only interpolation. Direct light (and emitters seen directly) as pt with no bounces.
    PathTracerSettings direct = rs.pt;
    direct.bounces = 0;
    const auto t1 = std::chrono::steady_clock::now();
    FrameResult result = renderImage(camera, frame, rs, progress, [&](const Ray &ray, PCG32 &rng, RayCounters &rays, LookupCounters &lookups) {
        ++rays.camera;
        Hit hit;
        if (!accel.intersect(ray, hit)) return Color3f(Color3f::Zero());
        const Color3f L = radianceFromHit(accel, emitters, direct, ray, hit, true, rng, rays);
        const ShadingPoint sp = makeShadingPoint(accel.scene(), hit, -ray.d);
        if (!indirect || sp.material->isEmitter()) return L;
        const Color3f albedo = sp.material->bsdf->diffuseReflectance();
        if (!(albedo > 0.0f).any()) return L;
        const auto tLookup = std::chrono::steady_clock::now();
        const Interpolation in = cache.interpolate(hit.p, sp.frame.n);
        lookups.irradiance.seconds += secondsSince(tLookup);
        ++lookups.irradiance.lookups;
        lookups.irradiance.recordsUsed += uint64_t(in.records);
        if (in.weightSum > 0.0f) return Color3f(L + albedo * kInvPi * in.E);
        // No usable record: a one-sample path-traced estimate of the indirect diffuse term.
        ++lookups.irradiance.fallbacks;
        const Vector3f d = sp.frame.toWorld(squareToCosineHemisphere(Point2f(rng.nextFloat(), rng.nextFloat())));
        const Ray gr(sp.spawnOrigin(d, accel.sceneScale()), d);
        Hit g;
        if (d.dot(sp.ng) <= 0.0f) return L;
        ++rays.indirect;
        if (!accel.intersect(gr, g)) return L;
        // E ~ pi L along a cosine-distributed direction, so albedo/pi E = albedo L.
        return Color3f(L + albedo * radianceFromHit(accel, emitters, ds.gather.pathTracing, gr, g, false, rng, rays));
    });
    stats.secondsShading = secondsSince(t1);
    stats.pixels = uint64_t(rs.width) * uint64_t(rs.height);
    result.rays += stats.recordRays;
    stats.lookups = result.lookups;
    if (recordsOut) *recordsOut = cache.records();
    return result;
}

} // namespace trc
