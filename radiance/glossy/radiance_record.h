// A radiance cache record (Krivanek et al. 2005): incoming indirect radiance
// at a point as real SH coefficients in the record's local frame, with
// per-coefficient translational gradients and the shared placement data.
#pragma once

#include "core/util/frame.h"
#include "radiance/cache/record_support.h"

#include <vector>

namespace trc {

struct RadianceRecord : RecordSupport {
    Frame frame;                ///< local frame (s, t, n = RecordSupport::n) the coefficients are expressed in
    int order = 0;              ///< SH order n: bands 0..n-1, n^2 coefficients per channel
    /// Coefficients of incoming indirect radiance, RGB interleaved: lambda[shIndex(l, m) * 3 + c].
    std::vector<float> lambda;
    /// d lambda / d s and d lambda / d t: per-coefficient translational gradients along the
    /// frame's tangents (same layout), per unit of world distance.
    std::vector<float> gradS, gradT;

    /// Checkpoints (core/util/binary_io.h): the support, frame, order, lambda, gradS, gradT; read refuses an
    /// order outside 1..30 and coefficient vectors of another length than the order's.
    void write(BinaryWriter &w) const;
    static RadianceRecord read(BinaryReader &in);
};

/// Every coefficient of Lambda and of its gradients is finite: a record that may be inserted (a NaN or Inf one is
/// rejected where it is made).
bool finiteValue(const RadianceRecord &r);

/// The clamped-cosine zonal coefficients z_l = 2 pi int_0^1 mu Pbar_l^0(mu) d mu, l = 0..kShMaxBand, so that
/// the irradiance of radiance with coefficients lambda about the frame's z axis is E = sum_l z_l lambda_l0.
const std::vector<double> &clampedCosineZonal();

/// E = sum_l z_l lambda_l0 (RGB) of interleaved coefficients of the given order.
Color3f impliedIrradiance(const float *lambda, int order);

} // namespace trc
