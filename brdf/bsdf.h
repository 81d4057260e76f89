// The BSDF interface. Queries are in the local shading frame, z = normal
// (Nori's convention): wi points toward the light, wo toward the viewer, both
// unit length. Every reflecting material is two-sided: the integrator flips
// the frame to the side of wo before it asks.
#pragma once

#include "core/math.h"

namespace trc {

class Bsdf {
public:
    virtual ~Bsdf() = default;
    /// f(wi, wo), without the cosine; zero when wi or wo is below the surface.
    virtual Color3f eval(const Vector3f &wi, const Vector3f &wo) const = 0;
    /// True when the reflection depends on the view direction (a specular lobe).
    virtual bool isGlossy() const = 0;
};

/// True when both directions are strictly above the local surface.
inline bool bothAbove(const Vector3f &wi, const Vector3f &wo) { return wi.z() > 0.0f && wo.z() > 0.0f; }

} // namespace trc
