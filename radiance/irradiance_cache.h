// The irradiance cache: records with neighbor clamping on insertion and
// weighted, gradient-corrected interpolation (Ward & Heckbert 1992;
// Tabellion & Lamorlette 2004; Krivanek et al. 2005 neighbor clamping).
#pragma once

#include "radiance/irradiance_record.h"
#include "radiance/record_octree.h"

#include <vector>

namespace trc {

enum class WeightKind { KappaMax, Ward };

struct IrradianceCacheSettings {
    /// User accuracy a: smaller is more accurate (more records). kappa = 1/a in
    /// the kappa-max weight, the threshold 1/a in Ward's. Default 1 (on cornell-box and diffuse-room at
    /// 128x128 it gives the error of a = 0.5 with a quarter of the records).
    float accuracy = 1.0f;
    WeightKind weight = WeightKind::KappaMax; ///< default kappa-max
    /// Interpolation needs at least this total weight; below it a new record is due. Default 0.3.
    float minWeight = 0.3f;
    bool neighborClamping = true; ///< Krivanek et al. 2005, default on
};

struct Interpolation {
    Color3f E = Color3f::Zero();
    float weightSum = 0.0f;
    int records = 0;
};

class IrradianceCache {
public:
    IrradianceCache(const Eigen::AlignedBox3f &sceneBounds, const IrradianceCacheSettings &settings);

    /// Adds a record whose radius, rMin, rMax are set; applies neighbor clamping.
    void insert(IrradianceRecord record);
    /// E(p) = sum w_i [E_i + (n_i x n).grad_r E_i + (p - p_i).grad_t E_i] / sum w_i (Ward & Heckbert 1992),
    /// each extrapolated term clamped to >= 0; records in front of p are skipped.
    Interpolation interpolate(const Point3f &p, const Normal3f &n) const;
    /// Weight of one record for a query (<= 0: unusable).
    float weight(const Point3f &p, const Normal3f &n, const IrradianceRecord &r) const;

    const std::vector<IrradianceRecord> &records() const { return records_; }
    const IrradianceCacheSettings &settings() const { return settings_; }
    float kappa() const { return 1.0f / settings_.accuracy; }

private:
    IrradianceCacheSettings settings_;
    std::vector<IrradianceRecord> records_;
    RecordOctree octree_;
};

/// Neighbor clamping between a new record and one already there (Krivanek et al. 2005):
/// R_new <- min(R_new, R_j + d), R_j <- min(R_j, R_new + d) on the unclamped radii,
/// then each re-clamped to its [rMin, rMax].
void neighborClamp(IrradianceRecord &fresh, IrradianceRecord &old);

} // namespace trc
