// Records of one kind with an octree over their extents: insertion with
// neighbor clamping (Krivanek et al. 2006) and the records usable at a query
// with their weights (Tabellion & Lamorlette 2004 or Ward 1988); docs/algorithms.md §5.
// Irradiance and radiance caches are this plus their own interpolation.
#pragma once

#include "radiance/cache/record_support.h"
#include "radiance/cache/record_octree.h"
#include "radiance/cache/weights.h"

#include <algorithm>
#include <vector>

namespace trc {

struct CacheSettings {
    /// User accuracy a: smaller is more accurate (more records). kappa = 1/a in
    /// the kappa-max weight, the threshold 1/a in Ward's. Default 1 (on cornell-box and diffuse-room at
    /// 128x128 it gives the error of a = 0.5 with a quarter of the records).
    float accuracy = 1.0f;
    WeightKind weight = WeightKind::KappaMax; ///< default kappa-max
    /// Interpolation needs at least this total weight; below it a new record is due. Default 0.3.
    float minWeight = 0.3f;
    bool neighborClamping = true; ///< Krivanek et al. 2006 (docs/algorithms.md §5.6), default on
    /// --lookup-spread s: lookups weigh records as at accuracy a s, i.e. as if each reached s times as far in
    /// distance and in normal (placement's coverage keeps a), so that more records blend and their noise shows less
    /// (docs/algorithms.md §5.7). Default 1.5 (runs of 2026-12-20 on every shipped scene: relMSE 1-18% and FLIP 2-12%
    /// lower than at 1; 2 blurs light on some).
    float lookupSpread = 1.5f;
};

/// Neighbor clamping between a new record and one already there (Krivanek et al. 2006; docs/algorithms.md §5.6):
/// R_new <- min(R_new, R_j + d), R_j <- min(R_j, R_new + d) on the unclamped radii,
/// then each re-clamped to its [rMin, rMax].
void neighborClamp(RecordSupport &fresh, RecordSupport &old);

template <class Record> class RecordCache {
public:
    RecordCache(const Eigen::AlignedBox3f &sceneBounds, const CacheSettings &settings)
        : settings_(settings), octree_(sceneBounds), clampOctree_(sceneBounds) {}

    /// Adds a record whose radius, rMin, rMax are set; applies neighbor clamping (when the settings ask for it
    /// and clamp is true: records carried over from earlier frames were clamped when they were made). Returns its index.
    uint32_t insert(Record record, bool clamp = true) {
        if (clamp && settings_.neighborClamping) {
            // Records whose centres lie within the new record's radius, and those whose radius covers the new record.
            std::vector<uint32_t> near = octree_.queryBall(record.p, record.unclampedRadius);
            clampOctree_.lookup(record.p, [&](uint32_t id) { near.push_back(id); });
            std::sort(near.begin(), near.end());
            near.erase(std::unique(near.begin(), near.end()), near.end());
            for (uint32_t id : near) {
                const float d = (records_[id].p - record.p).norm();
                if (d < record.unclampedRadius || d < records_[id].unclampedRadius) neighborClamp(record, records_[id]);
            }
        }
        const uint32_t id = uint32_t(records_.size());
        // Lookups see the records within their reach max(1, s) R a, the only ones that can weigh above 0 at the lookup
        // spread s or at placement's 1 (a radius only shrinks later, under neighbor clamping); neighbor clamping needs
        // those whose radius covers a point.
        octree_.insert(id, record.p, recordReach(record, kappa(), std::max(1.0f, settings_.lookupSpread)));
        if (settings_.neighborClamping) clampOctree_.insert(id, record.p, std::max(record.radius, record.unclampedRadius));
        records_.push_back(std::move(record));
        return id;
    }

    /// Weight of one record for a query (<= 0: unusable) at spread s (§5.7); records in front of p are unusable.
    float weight(const Point3f &p, const Normal3f &n, const RecordSupport &r, float spread = 1.0f) const {
        if (inFront(p, n, r)) return 0.0f;
        return settings_.weight == WeightKind::KappaMax ? weightKappaMax(p, n, r, kappa(), spread) : weightWard(p, n, r, settings_.accuracy, spread);
    }

    /// Calls visit(id, record, w) for every record a lookup at (p, n) weighs above 0 (at the lookup spread), in
    /// insertion order per octree node.
    template <class F> void forEachUsable(const Point3f &p, const Normal3f &n, F &&visit) const { forEachWeighted(p, n, settings_.lookupSpread, visit); }

    /// The total weight of the records covering (p, n), at spread 1: below settings().minWeight a new record is due.
    float weightSum(const Point3f &p, const Normal3f &n) const {
        float sum = 0.0f;
        forEachWeighted(p, n, 1.0f, [&](uint32_t, const Record &, float w) { sum += w; });
        return sum;
    }

    const std::vector<Record> &records() const { return records_; }
    const CacheSettings &settings() const { return settings_; }
    float kappa() const { return 1.0f / settings_.accuracy; }

private:
    template <class F> void forEachWeighted(const Point3f &p, const Normal3f &n, float spread, F &&visit) const {
        octree_.lookup(p, [&](uint32_t id) {
            const Record &r = records_[id];
            const float w = weight(p, n, r, spread);
            if (w > 0.0f) visit(id, r, w);
        });
    }

    CacheSettings settings_;
    std::vector<Record> records_;
    RecordOctree octree_;      ///< over each record's reach max(1, s) R a (recordReach): the records a lookup may weigh above 0
    RecordOctree clampOctree_; ///< over max(R, unclamped R): the records whose radius covers a point (neighbor clamping)
};

} // namespace trc
