// Tile-parallel rendering of one frame with stratified sub-pixel samples and
// a box filter. Each sample draws from its own generator seeded by
// (seed, frame, pixel, sample), so the image is bit-identical for any thread count.
#pragma once

#include "core/accel.h"
#include "core/image.h"
#include "core/path_tracer.h"
#include "core/progress.h"

namespace trc {

struct RenderSettings {
    int width = 256, height = 256;  ///< image size (the scene's unless overridden)
    int spp = 16;                   ///< samples per pixel, default 16
    uint64_t seed = 0;              ///< user seed, default 0
    PathTracerSettings pt;
};

struct FrameResult {
    Image image;
    RayCounters rays;
    uint64_t invalidSamples = 0; ///< NaN/Inf path samples, replaced by black
};

/// Side of the square tiles the frame is split into.
constexpr int kTileSize = 16;
int tileCount(int width, int height);

/// The sx x sy strata grid for n samples: the largest sx <= sqrt(n) dividing n.
void strataGrid(int n, int &sx, int &sy);

/// Renders frame `frame` of accel's scene (accel is moved to that frame).
FrameResult renderFrame(Accel &accel, int frame, const RenderSettings &settings, ProgressReporter *progress);

} // namespace trc
