// The radiance cache (Krivanek et al. 2005): radiance records with weighted,
// gradient-corrected interpolation of their SH coefficients, and the outgoing
// radiance of a glossy BRDF from the interpolated coefficients.
//
// Each record is stored a second time rotated to world space, D(F_k) lambda_k
// (and its gradients), at insertion. Because D is a homomorphism,
//   sum_k w_k D(F_p^T F_k) [lambda_k + grad] = D(F_p^T) sum_k w_k D(F_k) [lambda_k + grad],
// so the interpolation of Krivanek et al. 2005 (eq. 11) is a weighted sum in world space followed by
// ONE rotation per lookup, exactly equal to rotating every record. Where every usable record has the
// shading point's own frame (flat surfaces: the frame is a function of the normal alone), D(F_p^T F_k) = I
// and the local coefficients are summed with no rotation at all. The view's azimuth is then reached by
// the BRDF table's z-rotation (O(n^2)).
#pragma once

#include "brdf/brdf_sh_table.h"
#include "brdf/ggx.h"
#include "brdf/roughness_sh_table.h"
#include "radiance/glossy/radiance_record.h"
#include "radiance/cache/record_cache.h"

namespace trc {

/// SH rotations of interpolated radiance into a shading frame, and their time summed over threads.
struct ShRotationCounters {
    uint64_t rotations = 0;
    double seconds = 0.0;
    ShRotationCounters &operator+=(const ShRotationCounters &o) {
        rotations += o.rotations;
        seconds += o.seconds;
        return *this;
    }

    /// Checkpoints (core/util/binary_io.h): rotations, seconds.
    void write(BinaryWriter &w) const;
    static ShRotationCounters read(BinaryReader &in);
};

struct RadianceInterpolation {
    float weightSum = 0.0f;
    int records = 0;
};

class RadianceCache : public RecordCache<RadianceRecord> {
public:
    using RecordCache::RecordCache;

    /// Adds a record (radius set); stores its world-space copy. Returns its index. clamp: as RecordCache::insert.
    uint32_t insert(RadianceRecord record, bool clamp = true);

    /// Coefficients of incoming radiance at p in the shading frame F, bands 0..order-1 (order <= the records'),
    /// into local[shIndex(l, m) * 3 + c]: D(F^T F_k) sum_k w_k [L_k + (s_k.dp) dL_k/ds + (t_k.dp) dL_k/dt] / sum_k w_k.
    /// A record's gradient term is dropped where it would make the irradiance the record implies
    /// about its own normal negative. local is zero when no record is usable. scratch holds order^2 * 3
    /// floats. The rotations are counted and timed in counters: none when every record shares F, else one
    /// (two when records sharing F come before the first that does not).
    RadianceInterpolation interpolate(const Point3f &p, const Frame &F, int order, float *local, float *scratch, ShRotationCounters &counters) const;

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

/// L_o(wo) = sum_lm lambda_lm f_lm(theta_o, phi_o) (Krivanek et al. 2005 eq. 4) for coefficients in the
/// shading frame and woLocal in that frame, the table z-rotated to phi_o. Clamped to >= 0 per channel (SH
/// ringing can go negative). 0 for woLocal at or below the shading hemisphere (woLocal.z <= 0, possible with smooth
/// normals), where every BRDF is 0. scratch holds table.order^2 * 3 floats.
Color3f outgoingRadiance(const float *local, const BrdfShTable &table, const Vector3f &woLocal, float *scratch);
/// The same for a textured material's GGX at one point, from the table over roughness: bands 0..order-1 of `local`,
/// f_lm = diffuse L_lm + specular S_lm(alpha) (docs/algorithms.md §2.3.1); scratch holds order^2 floats.
Color3f outgoingRadiance(const float *local, const RoughnessShTable &table, int order, const GGX &ggx, const Vector3f &woLocal, float *scratch);

} // namespace trc
