// A surface point prepared for shading, and next-event estimation of direct
// light (area emitters and point lights) at it.
#pragma once

#include "core/accel.h"
#include "core/emitters.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/stats.h"

namespace trc {

struct ShadingPoint {
    Hit hit;
    Frame frame;              ///< shading frame, n on the side of wo (two-sided materials)
    Normal3f ng;              ///< geometric normal on the side of wo
    Vector3f wo;              ///< toward the viewer, world space
    const Material *material = nullptr;

    /// Offset origin for a ray leaving toward world direction d.
    Point3f spawnOrigin(const Vector3f &d, float sceneScale) const {
        return offsetRayOrigin(hit.p, d.dot(ng) >= 0.0f ? ng : Normal3f(-ng), sceneScale);
    }
};

/// Orients the hit's normals toward wo (the negated ray direction).
ShadingPoint makeShadingPoint(const Scene &scene, const Hit &hit, const Vector3f &wo);

/// Emitted radiance toward wo of an emitter hit (front side only), else zero.
Color3f emitted(const ShadingPoint &sp);

/// Reflected direct light at a non-emitter point: one sample of an area
/// emitter (chosen by area x luminance) plus every point light, each with a
/// shadow ray. Uses only BSDF eval (no MIS).
Color3f directLight(const Accel &accel, const Emitters &emitters, const ShadingPoint &sp, PCG32 &rng, RayCounters &rays);

} // namespace trc
