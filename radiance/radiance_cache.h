// The radiance cache (Krivanek et al. 2005): radiance records with weighted,
// gradient-corrected interpolation of their SH coefficients, and the outgoing
// radiance of a glossy BRDF from the interpolated coefficients.
//
// Each record is stored a second time rotated to world space, D(F_k) lambda_k
// (and its gradients), at insertion. Because D is a homomorphism,
//   sum_k w_k D(F_p^T F_k) [lambda_k + grad] = D(F_p^T) sum_k w_k D(F_k) [lambda_k + grad],
// so the interpolation of Krivanek et al. 2005 (eq. 11) is a weighted sum in world space followed by
// ONE rotation per lookup, exactly equal to rotating every record; the rotation is fused with the
// z-rotation that brings the BRDF table to the view's azimuth.
#pragma once

#include "brdf/brdf_sh_table.h"
#include "core/renderer.h"
#include "radiance/radiance_record.h"
#include "radiance/record_cache.h"

namespace trc {

struct RadianceInterpolation {
    float weightSum = 0.0f;
    int records = 0;
};

class RadianceCache : public RecordCache<RadianceRecord> {
public:
    using RecordCache::RecordCache;

    /// Adds a record (radius set); stores its world-space copy. Returns its index.
    uint32_t insert(RadianceRecord record);

    /// World-space coefficients of incoming radiance at (p, n), bands 0..order-1 (order <= the records'),
    /// into world[shIndex(l, m) * 3 + c]: sum_k w_k [L_k + (s_k.dp) dL_k/ds + (t_k.dp) dL_k/dt] / sum_k w_k.
    /// A record's gradient term is dropped where it would make the irradiance the record implies
    /// about its own normal negative. world is zero when no record is usable.
    RadianceInterpolation interpolate(const Point3f &p, const Normal3f &n, int order, float *world) const;

private:
    /// A record in world space: D(F_k) lambda_k and its gradients, with the tangents they go with and
    /// the implied irradiance and its gradients (for the sign test).
    struct WorldRecord {
        std::vector<float> lambda, gradS, gradT;
        Vector3f s, t;
        Color3f E, dEs, dEt;
    };
    std::vector<WorldRecord> world_;
};

/// L_o(wo) = sum_lm lambda'_lm f_lm(theta_o, 0), lambda' = D(Rz(-phi_o) F^T) world: the interpolated
/// coefficients rotated into the shading frame F turned about n to the view's azimuth phi_o (woLocal in F),
/// against the table's order^2 coefficients. Clamped to >= 0 per channel (SH ringing can go negative).
/// scratch holds at least 2 table.order^2 * 3 floats. Counts the rotation and its time in counters.
Color3f outgoingRadiance(const float *world, const BrdfShTable &table, const Frame &shading, const Vector3f &woLocal, float *scratch,
                         LookupCounters &counters);

} // namespace trc
