#include "brdf/diffuse.h"

namespace trc {

Color3f Diffuse::eval(const Vector3f &wi, const Vector3f &wo) const {
    if (!bothAbove(wi, wo)) return Color3f::Zero();
    return albedo_ * kInvPi;
}

} // namespace trc
