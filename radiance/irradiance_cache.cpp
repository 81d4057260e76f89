#include "radiance/irradiance_cache.h"

#include "radiance/weights.h"

#include <algorithm>

namespace trc {

IrradianceCache::IrradianceCache(const Eigen::AlignedBox3f &sceneBounds, const IrradianceCacheSettings &settings)
    : settings_(settings), octree_(sceneBounds) {}

void neighborClamp(IrradianceRecord &fresh, IrradianceRecord &old) {
    const float d = (fresh.p - old.p).norm();
    fresh.unclampedRadius = std::min(fresh.unclampedRadius, old.unclampedRadius + d);
    old.unclampedRadius = std::min(old.unclampedRadius, fresh.unclampedRadius + d);
    fresh.radius = std::min(fresh.radius, clampRadius(fresh));
    old.radius = std::min(old.radius, clampRadius(old));
}

float IrradianceCache::weight(const Point3f &p, const Normal3f &n, const IrradianceRecord &r) const {
    if (inFront(p, n, r)) return 0.0f;
    return settings_.weight == WeightKind::KappaMax ? weightKappaMax(p, n, r, kappa()) : weightWard(p, n, r, settings_.accuracy);
}

void IrradianceCache::insert(IrradianceRecord record) {
    if (settings_.neighborClamping) {
        // Records whose centres lie within the new record's radius, and those whose radius covers the new record.
        std::vector<uint32_t> near = octree_.queryBall(record.p, record.unclampedRadius);
        octree_.lookup(record.p, [&](uint32_t id) { near.push_back(id); });
        std::sort(near.begin(), near.end());
        near.erase(std::unique(near.begin(), near.end()), near.end());
        for (uint32_t id : near) {
            const float d = (records_[id].p - record.p).norm();
            if (d < record.unclampedRadius || d < records_[id].unclampedRadius) neighborClamp(record, records_[id]);
        }
    }
    const uint32_t id = uint32_t(records_.size());
    records_.push_back(record);
    // Stored over max(R, reach): lookups at a new record's position then also find the records
    // whose radius (not only whose weighted reach) covers it, as neighbor clamping needs.
    octree_.insert(id, record.p, std::max(record.unclampedRadius > 0.0f ? std::max(record.radius, record.unclampedRadius) : record.radius,
                                          recordReach(record, kappa())));
}

Interpolation IrradianceCache::interpolate(const Point3f &p, const Normal3f &n) const {
    Interpolation out;
    octree_.lookup(p, [&](uint32_t id) {
        const IrradianceRecord &r = records_[id];
        const float w = weight(p, n, r);
        if (!(w > 0.0f)) return;
        const Eigen::RowVector3f rot = (r.n.cross(n)).transpose() * r.rotationalGradient;
        const Eigen::RowVector3f trans = (p - r.p).transpose() * r.translationalGradient;
        const Color3f value = (r.E + Color3f(rot.x(), rot.y(), rot.z()) + Color3f(trans.x(), trans.y(), trans.z())).max(0.0f);
        out.E += w * value;
        out.weightSum += w;
        ++out.records;
    });
    if (out.weightSum > 0.0f) out.E /= out.weightSum;
    return out;
}

} // namespace trc
