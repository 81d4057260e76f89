// The irradiance record (Ward 1988; Ward & Heckbert 1992): indirect irradiance
// at a point with its validity radius and gradients.
#pragma once

#include "radiance/cache/record_support.h"

namespace trc {

struct IrradianceRecord : RecordSupport {
    Color3f E = Color3f::Zero();         ///< irradiance of indirect light
    Eigen::Matrix3f rotationalGradient = Eigen::Matrix3f::Zero();    ///< column c: world d E_c / d(rotation axis)
    Eigen::Matrix3f translationalGradient = Eigen::Matrix3f::Zero(); ///< column c: world d E_c / dx

    /// Checkpoints (core/util/binary_io.h): the support, then E and its gradients.
    void write(BinaryWriter &w) const;
    static IrradianceRecord read(BinaryReader &in);
};

/// E and both gradients are finite: a record that may be inserted (a NaN or Inf one is rejected where it is made).
bool finiteValue(const IrradianceRecord &r);

} // namespace trc
