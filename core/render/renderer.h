// Tile-parallel rendering of one frame with stratified sub-pixel samples and
// a box filter, with the first-hit albedo, normal and material layers beside the colour. Each sample draws from its own generator seeded by
// (seed, frame, pixel, sample) (frame 0 for every frame with static noise), so the image is bit-identical
// for any thread count.
#pragma once

#include "core/render/accel.h"
#include "core/render/aov.h"
#include "core/scene/camera.h"
#include "core/image/image.h"
#include "core/render/path_tracer.h"
#include "core/util/enum_names.h"
#include "core/util/progress.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <mutex>

namespace trc {

/// --noise: whether the pixel samples change from frame to frame.
enum class NoiseKind {
    Static,   ///< every frame draws the same pixel samples (noise stays put instead of flickering)
    PerFrame, ///< fresh samples each frame
};

/// static, per-frame.
const EnumNames<NoiseKind> &noiseKindNames();

struct RenderSettings {
    int width = 256, height = 256;  ///< image size (the scene's unless overridden)
    int spp = 16;                   ///< samples per pixel, default 16
    uint64_t seed = 0;              ///< user seed, default 0
    NoiseKind noise = NoiseKind::Static; ///< default static; frame 0 is the same either way
    PathTracerSettings pt;
};

/// The frame the sample generators of `frame` are seeded with: 0 with static noise, else the frame.
inline uint32_t noiseFrame(const RenderSettings &settings, int frame) { return settings.noise == NoiseKind::Static ? 0u : uint32_t(frame); }

/// The counters of a renderImage caller that count nothing (pt mode).
struct NoCounters {
    NoCounters &operator+=(const NoCounters &) { return *this; }
};

struct FrameResult {
    Image image;  ///< colour
    Image albedo; ///< the first hits' albedo, averaged over each pixel's samples (docs/algorithms.md §8.4)
    Image normal; ///< the first hits' world-space shading normal (x, y, z), averaged and not renormalized
    Image material; ///< in every channel: the index in Scene::materials most of the pixel's first hits have, -1 where most escape
    RayCounters rays;
    uint64_t invalidSamples = 0; ///< NaN/Inf path samples, replaced by black
};

/// Side of the square tiles the frame is split into.
constexpr int kTileSize = 16;
int tileCount(int width, int height);

/// The sx x sy strata grid for n samples: the largest sx <= sqrt(n) dividing n.
void strataGrid(int n, int &sx, int &sy);

/// Renders an image whose every sample is radiance(firstHit, rng, rays, counters, pixel), firstHit the shading point
/// where the sample's camera ray first meets accel's scene (black where it escapes, with no call), and the AOV layers
/// of those first hits. Each tile keeps its own Counters (summed into `counters`, which must start at zero, in no fixed
/// order: counts only, never pixels).
template <class Counters, class RadianceFn>
FrameResult renderImage(const Accel &accel, const Camera &camera, int frame, const RenderSettings &settings, ProgressReporter *progress,
                        Counters &counters, RadianceFn &&radiance) {
    FrameResult result;
    result.image = Image(settings.width, settings.height);
    result.albedo = Image(settings.width, settings.height);
    result.normal = Image(settings.width, settings.height);
    result.material = Image(settings.width, settings.height);
    const int tilesX = (settings.width + kTileSize - 1) / kTileSize;
    int sx, sy;
    strataGrid(settings.spp, sx, sy);
    std::mutex mutex;
    tbb::parallel_for(tbb::blocked_range<int>(0, tileCount(settings.width, settings.height), 1), [&](const tbb::blocked_range<int> &range) {
        for (int tile = range.begin(); tile < range.end(); ++tile) {
            RayCounters rays;
            Counters tileCounters;
            uint64_t invalid = 0;
            MaterialVote vote;
            const int x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
            for (int y = y0; y < std::min(y0 + kTileSize, settings.height); ++y)
                for (int x = x0; x < std::min(x0 + kTileSize, settings.width); ++x) {
                    const uint64_t pixel = uint64_t(y) * uint64_t(settings.width) + uint64_t(x);
                    // The pixel is the mean of its samples (box filter, docs/algorithms.md §8.1), summed in double: a
                    // float sum of 1024-4096 samples drops the low bits of every addend (5e-5 relative at 4096).
                    Eigen::Array3d sum = Eigen::Array3d::Zero(), albedoSum = Eigen::Array3d::Zero(), normalSum = Eigen::Array3d::Zero();
                    vote.clear();
                    for (int s = 0; s < settings.spp; ++s) {
                        PCG32 rng = sampleRng(settings.seed, noiseFrame(settings, frame), pixel, uint32_t(s));
                        // Stratum (s % sx, s / sx) of the pixel, jittered.
                        const float px = float(x) + (float(s % sx) + rng.nextFloat()) / float(sx);
                        const float py = float(y) + (float(s / sx) + rng.nextFloat()) / float(sy);
                        const Ray ray = camera.generateRay(px, py);
                        ++rays.camera;
                        Hit hit;
                        const bool found = accel.intersect(ray, hit);
                        const ShadingPoint sp = found ? makeShadingPoint(accel.scene(), hit, -ray.d) : ShadingPoint();
                        const SampleAov aov = firstHitAov(found ? &sp : nullptr);
                        // The AOVs get the colour's box filter over the same samples (docs/algorithms.md §8.4).
                        albedoSum += aov.albedo.cast<double>();
                        normalSum += aov.normal.array().cast<double>();
                        vote.add(aov.material); // the material layer is the samples' majority (docs/algorithms.md §8.4)
                        Color3f L = found ? radiance(sp, rng, rays, tileCounters, pixel) : Color3f(Color3f::Zero());
                        if (!isFinite(L)) { // a NaN or Inf sample must never reach the image; it is counted
                            L = Color3f::Zero();
                            ++invalid;
                        }
                        sum += L.cast<double>();
                    }
                    result.image.at(x, y) = (sum / double(settings.spp)).cast<float>();
                    result.albedo.at(x, y) = (albedoSum / double(settings.spp)).cast<float>();
                    result.normal.at(x, y) = (normalSum / double(settings.spp)).cast<float>();
                    result.material.at(x, y) = Color3f::Constant(float(vote.winner()));
                }
            {
                std::lock_guard<std::mutex> lock(mutex);
                result.rays += rays;
                counters += tileCounters;
                result.invalidSamples += invalid;
            }
            if (progress) progress->update(1);
        }
    });
    return result;
}

/// The camera of accel's scene at a frame, for an image of the settings' size.
Camera frameCamera(const Scene &scene, int frame, const RenderSettings &settings);

/// Renders frame `frame` of accel's scene in pt mode (accel is moved to that frame).
FrameResult renderFrame(Accel &accel, int frame, const RenderSettings &settings, ProgressReporter *progress);

} // namespace trc
