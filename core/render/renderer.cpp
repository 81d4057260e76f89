#include "core/render/renderer.h"

namespace trc {

const EnumNames<NoiseKind> &noiseKindNames() {
    static const EnumNames<NoiseKind> names("noise kind", {{NoiseKind::Static, "static"}, {NoiseKind::PerFrame, "per-frame"}});
    return names;
}

int tileCount(int width, int height) {
    return ((width + kTileSize - 1) / kTileSize) * ((height + kTileSize - 1) / kTileSize);
}

void strataGrid(int n, int &sx, int &sy) {
    sx = 1;
    for (int d = 1; d * d <= n; ++d)
        if (n % d == 0) sx = d;
    sy = n / sx;
}

Camera frameCamera(const Scene &scene, int frame, const RenderSettings &settings) {
    return Camera::lookAt(scene.camera.eval(float(frame)), scene.fov, settings.width, settings.height);
}

FrameResult renderFrame(Accel &accel, int frame, const RenderSettings &settings, ProgressReporter *progress) {
    accel.setFrame(float(frame));
    const Emitters emitters(accel);
    NoCounters none;
    const Camera camera = frameCamera(accel.scene(), frame, settings);
    if (settings.pt.batching == PathBatching::Waves)
        return renderImageBatched(accel, camera, frame, settings, progress, none, [&](SampleBatch &batch, RayCounters &rays, NoCounters &, Color3f *L) {
            radianceBatch(accel, emitters, settings.pt, true, batch, L, rays);
        });
    return renderImage(accel, camera, frame, settings, progress, none, [&](const ShadingPoint &first, PCG32 &rng, RayCounters &rays, NoCounters &, uint64_t) {
        return radianceAt(accel, emitters, settings.pt, first, true, rng, rays);
    });
}

} // namespace trc
