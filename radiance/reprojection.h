// Estimating a record's incoming light at the next frame from the data of the
// current one (Gautron et al. 2007, ALGORITHMS.md 1.5): the strata's hit
// points are moved with their objects' known animation, re-binned into the
// record's hemisphere at the next frame (the record moved too if it sits on a
// moving object), depth-culled (the nearest point wins a stratum) and the
// holes filled from the nearest filled stratum. The estimate's E (or Lambda)
// gives the record's predicted change, hence its lifespan.
#pragma once

#include "radiance/hemisphere.h"

#include <vector>

namespace trc {

/// The stratum of strata layout `layout` that local direction d (z > 0) falls in, as j * N + k.
size_t stratumOf(const StrataLayout &layout, const Vector3f &d);

/// One stratum's content to reproject: its radiance and, for a hit, where the hit point is at the next
/// frame (world space). A miss keeps its stratum (light from infinitely far, black in trc's scenes).
struct MovedStratum {
    Color3f radiance = Color3f::Zero();
    bool hit = false;
    Point3f next = Point3f::Zero(); ///< the hit point at the next frame
};

/// The strata at the next frame of a record at pNext with frame frameNext (frameNext.n its normal),
/// from the current strata's moved content (same order as `layout`'s strata). Depth culling keeps the
/// nearest point per stratum (a hit beats a miss); a stratum nothing landed in takes the radiance and
/// distance of the nearest filled stratum in (j, k) (phi wrapping), its direction the stratum's centre.
/// Points at or below the tangent plane are dropped. minDistance floors the distances (the footprint).
HemisphereStrata reprojectStrata(const StrataLayout &layout, const std::vector<MovedStratum> &moved, const Point3f &pNext, const Frame &frameNext,
                                 float minDistance);

} // namespace trc
