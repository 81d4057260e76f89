#include "core/render/aov.h"

namespace trc {

SampleAov firstHitAov(const ShadingPoint *sp) {
    SampleAov aov;
    if (!sp) return aov; // nothing behind the scene: no surface, no normal (docs/algorithms.md §8.4)
    aov.normal = sp->frame.n;
    // An emitter's pixel is its own radiance, nothing reflected: albedo 1, as OIDN takes a background (docs/algorithms.md §8.4).
    aov.albedo = sp->material->isEmitter() ? Color3f(Color3f::Ones()) : sp->material->bsdf->directionalAlbedo(sp->woLocal);
    return aov;
}

} // namespace trc
