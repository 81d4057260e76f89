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

#include <algorithm>
#include <mutex>
#include <vector>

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

/// Camera samples a tile traces and shades together: whole pixels, at least this many samples.
constexpr int kBatchSamples = 256;

/// Renders an image whose samples are shaded a batch at a time by shade(batch, rays, counters, L), which sets L[i]
/// for each sample of the batch (black where it has no first hit), and the AOV layers of the samples' first hits.
/// A batch is whole pixels of one tile, in order, at least kBatchSamples samples (the tile's last may hold fewer);
/// its camera rays are traced in packets, and each sample's generator has drawn its sub-pixel position; shade may
/// change the batch's points (the AOVs are taken before). Each tile
/// keeps its own Counters (summed into `counters`, which must start at zero, in no fixed order: counts only, never
/// pixels).
template <class Counters, class ShadeFn>
FrameResult renderImageBatched(const Accel &accel, const Camera &camera, int frame, const RenderSettings &settings, ProgressReporter *progress,
                               Counters &counters, ShadeFn &&shade) {
    FrameResult result;
    result.image = Image(settings.width, settings.height);
    result.albedo = Image(settings.width, settings.height);
    result.normal = Image(settings.width, settings.height);
    result.material = Image(settings.width, settings.height);
    const int tilesX = (settings.width + kTileSize - 1) / kTileSize;
    const int pixelsPerBatch = std::max(1, (kBatchSamples + settings.spp - 1) / settings.spp);
    int sx, sy;
    strataGrid(settings.spp, sx, sy);
    std::mutex mutex;
    tbb::parallel_for(tbb::blocked_range<int>(0, tileCount(settings.width, settings.height), 1), [&](const tbb::blocked_range<int> &range) {
        SampleBatch batch;
        std::vector<Ray> cameraRays;
        std::vector<Hit> hits;
        std::vector<Color3f> L;
        std::vector<SampleAov> aovs;
        for (int tile = range.begin(); tile < range.end(); ++tile) {
            RayCounters rays;
            Counters tileCounters;
            uint64_t invalid = 0;
            MaterialVote vote;
            const int x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
            const int w = std::min(x0 + kTileSize, settings.width) - x0, h = std::min(y0 + kTileSize, settings.height) - y0;
            for (int first = 0; first < w * h; first += pixelsPerBatch) {
                const int last = std::min(w * h, first + pixelsPerBatch);
                batch.clear();
                cameraRays.clear();
                for (int i = first; i < last; ++i) {
                    const int x = x0 + i % w, y = y0 + i / w;
                    const uint64_t pixel = uint64_t(y) * uint64_t(settings.width) + uint64_t(x);
                    for (int s = 0; s < settings.spp; ++s) {
                        PCG32 rng = sampleRng(settings.seed, noiseFrame(settings, frame), pixel, uint32_t(s));
                        // Stratum (s % sx, s / sx) of the pixel, jittered.
                        const float px = float(x) + (float(s % sx) + rng.nextFloat()) / float(sx);
                        const float py = float(y) + (float(s / sx) + rng.nextFloat()) / float(sy);
                        cameraRays.push_back(camera.generateRay(px, py));
                        batch.rngs.push_back(rng);
                        batch.pixels.push_back(pixel);
                    }
                }
                const size_t n = cameraRays.size();
                rays.camera += n;
                hits.resize(n);
                batch.found.assign(n, 0);
                accel.intersect(cameraRays.data(), n, hits.data(), batch.found.data());
                aovs.clear();
                for (size_t j = 0; j < n; ++j) {
                    batch.points.push_back(batch.found[j] ? makeShadingPoint(accel.scene(), hits[j], -cameraRays[j].d) : ShadingPoint());
                    aovs.push_back(firstHitAov(batch.found[j] ? &batch.points[j] : nullptr));
                }
                L.resize(n);
                shade(batch, rays, tileCounters, L.data());
                for (int i = first, j = 0; i < last; ++i) {
                    // The pixel is the mean of its samples (box filter, docs/algorithms.md §8.1), summed in double: a
                    // float sum of 1024-4096 samples drops the low bits of every addend (5e-5 relative at 4096).
                    Eigen::Array3d sum = Eigen::Array3d::Zero(), albedoSum = Eigen::Array3d::Zero(), normalSum = Eigen::Array3d::Zero();
                    vote.clear();
                    for (int s = 0; s < settings.spp; ++s, ++j) {
                        const SampleAov &aov = aovs[size_t(j)];
                        // The AOVs get the colour's box filter over the same samples (docs/algorithms.md §8.4).
                        albedoSum += aov.albedo.cast<double>();
                        normalSum += aov.normal.array().cast<double>();
                        vote.add(aov.material); // the material layer is the samples' majority (docs/algorithms.md §8.4)
                        Color3f &v = L[size_t(j)];
                        if (!isFinite(v)) { // a NaN or Inf sample must never reach the image; it is counted
                            v = Color3f::Zero();
                            ++invalid;
                        }
                        sum += v.cast<double>();
                    }
                    const int x = x0 + i % w, y = y0 + i / w;
                    result.image.at(x, y) = (sum / double(settings.spp)).cast<float>();
                    result.albedo.at(x, y) = (albedoSum / double(settings.spp)).cast<float>();
                    result.normal.at(x, y) = (normalSum / double(settings.spp)).cast<float>();
                    result.material.at(x, y) = Color3f::Constant(float(vote.winner()));
                }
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

/// renderImageBatched with every sample shaded alone, in order, by radiance(firstHit, rng, rays, counters, pixel),
/// firstHit the shading point where the sample's camera ray first meets accel's scene (black where it escapes, with
/// no call).
template <class Counters, class RadianceFn>
FrameResult renderImage(const Accel &accel, const Camera &camera, int frame, const RenderSettings &settings, ProgressReporter *progress,
                        Counters &counters, RadianceFn &&radiance) {
    return renderImageBatched(accel, camera, frame, settings, progress, counters,
                              [&](SampleBatch &batch, RayCounters &rays, Counters &tileCounters, Color3f *L) {
                                  for (size_t j = 0; j < batch.size(); ++j)
                                      L[j] = batch.found[j] ? radiance(batch.points[j], batch.rngs[j], rays, tileCounters, batch.pixels[j])
                                                            : Color3f(Color3f::Zero());
                              });
}

/// The camera of accel's scene at a frame, for an image of the settings' size.
Camera frameCamera(const Scene &scene, int frame, const RenderSettings &settings);

/// Renders frame `frame` of accel's scene in pt mode (accel is moved to that frame).
FrameResult renderFrame(Accel &accel, int frame, const RenderSettings &settings, ProgressReporter *progress);

} // namespace trc
