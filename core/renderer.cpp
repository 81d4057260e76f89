#include "core/renderer.h"

#include "core/camera.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <mutex>

namespace trc {

int tileCount(int width, int height) {
    return ((width + kTileSize - 1) / kTileSize) * ((height + kTileSize - 1) / kTileSize);
}

void strataGrid(int n, int &sx, int &sy) {
    sx = 1;
    for (int d = 1; d * d <= n; ++d)
        if (n % d == 0) sx = d;
    sy = n / sx;
}

FrameResult renderFrame(Accel &accel, int frame, const RenderSettings &settings, ProgressReporter *progress) {
    accel.setFrame(float(frame));
    const Scene &scene = accel.scene();
    const Emitters emitters(accel);
    const Camera camera = Camera::lookAt(scene.camera.eval(float(frame)), scene.fov, settings.width, settings.height);
    FrameResult result;
    result.image = Image(settings.width, settings.height);
    const int tilesX = (settings.width + kTileSize - 1) / kTileSize;
    int sx, sy;
    strataGrid(settings.spp, sx, sy);
    std::mutex raysMutex;

    tbb::parallel_for(tbb::blocked_range<int>(0, tileCount(settings.width, settings.height), 1), [&](const tbb::blocked_range<int> &range) {
        for (int tile = range.begin(); tile < range.end(); ++tile) {
            RayCounters rays;
            uint64_t invalid = 0;
            const int x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
            for (int y = y0; y < std::min(y0 + kTileSize, settings.height); ++y)
                for (int x = x0; x < std::min(x0 + kTileSize, settings.width); ++x) {
                    const uint64_t pixel = uint64_t(y) * uint64_t(settings.width) + uint64_t(x);
                    Color3f sum = Color3f::Zero();
                    for (int s = 0; s < settings.spp; ++s) {
                        PCG32 rng = sampleRng(settings.seed, uint32_t(frame), pixel, uint32_t(s));
                        // Stratum (s % sx, s / sx) of the pixel, jittered.
                        const float px = float(x) + (float(s % sx) + rng.nextFloat()) / float(sx);
                        const float py = float(y) + (float(s / sx) + rng.nextFloat()) / float(sy);
                        Color3f L = tracePath(accel, emitters, settings.pt, camera.generateRay(px, py), rng, rays);
                        if (!isFinite(L)) { // a NaN or Inf sample must never reach the image; it is counted
                            L = Color3f::Zero();
                            ++invalid;
                        }
                        sum += L;
                    }
                    result.image.at(x, y) = sum / float(settings.spp);
                }
            {
                std::lock_guard<std::mutex> lock(raysMutex);
                result.rays += rays;
                result.invalidSamples += invalid;
            }
            if (progress) progress->update(1);
        }
    });
    return result;
}

} // namespace trc
