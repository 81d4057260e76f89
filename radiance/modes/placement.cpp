#include "radiance/modes/placement.h"

#include "core/render/ray_timing.h"
#include "core/util/timer.h"

#include <tbb/parallel_for.h>

#include <mutex>
#include <optional>

namespace trc {

namespace {

/// Seed salt that keeps record streams apart from pixel-sample streams.
constexpr uint64_t kRecordSalt = 0x9e3779b97f4a7c15ull;

/// Side of the projection of one pixel onto the surface at distance t, seen at cosine cosView.
float pixelFootprint(const Camera &camera, float t, float cosView) {
    return t * camera.pixelAngle() / std::sqrt(std::max(std::abs(cosView), 0.05f));
}

/// Which cache a material's indirect light comes from: radiance records, irradiance records
/// (also the diffuse term of sampled materials), or none (no diffuse term to cache).
enum class RecordNeed { None, Irradiance, Radiance };

RecordNeed recordNeed(const ShadingPlan &plan, const ShadingPoint &sp) {
    if (sp.material->isEmitter()) return RecordNeed::None;
    if (plan.kind[sp.materialIndex] == CacheKind::Radiance) return RecordNeed::Radiance;
    return (sp.bsdf->diffuseReflectance() > 0.0f).any() ? RecordNeed::Irradiance : RecordNeed::None;
}

struct Placement {
    RecordPlacement at;
    RecordNeed need;
};

/// Where a record for the surface seen through image position (px, py) would go, if anywhere.
std::optional<Placement> placementAt(const FrameContext &c, float px, float py, RayCounters &rays) {
    const Ray ray = c.camera.generateRay(px, py);
    ++rays.camera;
    Hit hit;
    if (!c.accel.intersect(ray, hit)) return std::nullopt;
    const ShadingPoint sp = makeShadingPoint(c.accel.scene(), hit, -ray.d);
    const RecordNeed need = recordNeed(c.plan, sp);
    if (need == RecordNeed::None) return std::nullopt;
    return Placement{RecordPlacement{hit.p, sp.frame.n, sp.ng, pixelFootprint(c.camera, hit.t, sp.ng.dot(sp.wo)), hit.object}, need};
}

/// True when the records already in the cache the placement needs cover it.
bool covered(const FrameCaches &caches, const Placement &pl) {
    if (pl.need == RecordNeed::Radiance) return caches.radiance.weightSum(pl.at.p, pl.at.n) >= caches.radiance.settings().minWeight;
    return caches.irradiance.weightSum(pl.at.p, pl.at.n) >= caches.irradiance.settings().minWeight;
}

/// A gathered record of either kind, with its strata and hits when the caller follows records over time.
struct Candidate {
    std::optional<IrradianceRecord> irradiance;
    std::optional<RadianceRecord> radiance;
    GatherTrace trace;
};

/// Pixels whose candidates a pass holds at once: placement memory stays bounded at any image size. The
/// records inserted do not depend on it (a candidate's gather reads no cache, and one skipped because an
/// earlier chunk covers it would have been found redundant at insertion); only fewer are gathered in vain.
constexpr size_t kChunkPixels = 4096;

/// The pixels of one pass in row-major order: the first pass takes every pixel of the `step` grid; a later one the
/// pixels at (ox, oy) + the `step` grid (one of the three sublattices of a grid half as coarse); next() hands them out a
/// chunk at a time.
class PassPixels {
public:
    PassPixels(const RenderSettings &rs, int step, int ox, int oy) : width_(rs.width), height_(rs.height), step_(step), ox_(ox), x_(ox), y_(oy) {}

    /// The next chunk (empty when the pass is done).
    const std::vector<uint64_t> &next() {
        chunk_.clear();
        while (y_ < height_ && chunk_.size() < kChunkPixels) {
            if (x_ < width_) chunk_.push_back(uint64_t(y_) * uint64_t(width_) + uint64_t(x_));
            x_ += step_;
            if (x_ >= width_) {
                x_ = ox_;
                y_ += step_;
            }
        }
        return chunk_;
    }

private:
    int width_, height_, step_, ox_;
    int x_, y_;
    std::vector<uint64_t> chunk_;
};

/// Inserts the candidates of a pass in pixel order, skipping those the records inserted before them cover.
void insertCandidates(const std::vector<uint64_t> &pixels, std::vector<Candidate> &candidates, const std::vector<std::optional<Placement>> &places,
                      FrameCaches &caches, CacheFrameStats &stats, PlacedRecords *placed) {
    for (size_t i = 0; i < pixels.size(); ++i) {
        Candidate &c = candidates[i];
        if (!c.irradiance && !c.radiance) continue;
        ++stats.candidatesComputed;
        if (covered(caches, *places[i])) continue;
        PlacedRecord pr;
        pr.radiance = bool(c.radiance);
        if (c.radiance) {
            pr.id = caches.radiance.insert(std::move(*c.radiance));
            ++stats.radianceRecordsCreated;
        } else {
            pr.id = caches.irradiance.insert(std::move(*c.irradiance));
            ++stats.recordsCreated;
        }
        if (placed) {
            pr.at = places[i]->at;
            pr.pixel = pixels[i];
            pr.trace = std::move(c.trace);
            placed->records.push_back(std::move(pr));
        }
    }
}

/// A gathered record with a NaN or Inf value is dropped where it is made, and counted: it never reaches a cache.
template <class R> void rejectNonFinite(std::optional<R> &r, uint64_t &rejected) {
    if (!r || finiteValue(*r)) return;
    r.reset();
    ++rejected;
}

/// One chunk of a placement pass: its pixels that lack coverage get a record computed in parallel, then inserted in order.
void placeChunk(const FrameContext &c, const std::vector<uint64_t> &pixels, FrameCaches &caches, CacheFrameStats &stats,
                PlacedRecords *placed) {
    std::vector<Candidate> candidates(pixels.size());
    std::vector<std::optional<Placement>> places(pixels.size());
    const GatherContext gather = c.gather();
    std::mutex mutex;
    tbb::parallel_for(size_t(0), pixels.size(), [&](size_t i) {
        RayCounters rays;
        RadianceRecordTimes times;
        const float px = float(pixels[i] % uint64_t(c.rs.width)) + 0.5f, py = float(pixels[i] / uint64_t(c.rs.width)) + 0.5f;
        places[i] = placementAt(c, px, py, rays);
        if (places[i] && !covered(caches, *places[i])) {
            PCG32 rng = recordRng(c.rs, c.frame, pixels[i]);
            GatherTrace *trace = placed && placed->traces ? &candidates[i].trace : nullptr;
            if (places[i]->need == RecordNeed::Radiance)
                candidates[i].radiance = computeRadianceRecord(gather, c.plan.borders, places[i]->at, rng, rays, {&times, trace});
            else
                candidates[i].irradiance = computeIrradianceRecord(gather, places[i]->at, rng, rays, trace);
        }
        uint64_t rejected = 0;
        rejectNonFinite(candidates[i].radiance, rejected);
        rejectNonFinite(candidates[i].irradiance, rejected);
        std::lock_guard<std::mutex> lock(mutex);
        stats.rejectedRecords += rejected;
        stats.recordRays += rays;
        stats.radianceTimes.projection += times.projection;
        stats.radianceTimes.gradients += times.gradients;
    });
    insertCandidates(pixels, candidates, places, caches, stats, placed);
}

/// One placement pass, a chunk of pixels at a time (docs/algorithms.md §6.3, the overture).
void placementPass(const FrameContext &c, PassPixels pass, FrameCaches &caches, CacheFrameStats &stats, PlacedRecords *placed) {
    for (const std::vector<uint64_t> *chunk = &pass.next(); !chunk->empty(); chunk = &pass.next()) placeChunk(c, *chunk, caches, stats, placed);
}

} // namespace

PCG32 recordRng(const RenderSettings &rs, int frame, uint64_t pixel) {
    return sampleRng(rs.seed ^ kRecordSalt, noiseFrame(rs, frame), pixel, 0);
}

void placeRecords(const FrameContext &c, FrameCaches &caches, CacheFrameStats &stats, PlacedRecords *placed) {
    const Timer t0;
    const RayTimes embree0 = RayTiming::totals();
    if (c.rs.pt.bounces >= 1) {
        int spacing = 1;
        while (spacing * 2 <= c.cs.overtureSpacing) spacing *= 2;
        placementPass(c, PassPixels(c.rs, spacing, 0, 0), caches, stats, placed);
        // Each finer grid in three sublattices, the cell centres first: a sublattice's pixels are two spacings apart,
        // so fewer of a pass's candidates, gathered together, cover one another (docs/algorithms.md §6.3).
        for (int s = spacing / 2; s >= 1; s /= 2)
            for (const auto &[ox, oy] : {std::pair<int, int>{s, s}, {s, 0}, {0, s}})
                for (const auto &[qx, qy] : {std::pair<int, int>{0, 0}, {2 * s, 2 * s}, {2 * s, 0}, {0, 2 * s}})
                    placementPass(c, PassPixels(c.rs, 4 * s, ox + qx, oy + qy), caches, stats, placed);
    }
    stats.secondsRecords += t0.seconds();
    stats.embreeSecondsRecords += (RayTiming::totals() - embree0).seconds;
}

} // namespace trc
