#include "radiance/temporal/reprojection.h"

#include <limits>

namespace trc {

size_t stratumOf(const StrataLayout &layout, const Vector3f &d) {
    const double cosT = std::clamp(double(d.z()), 0.0, 1.0);
    // Inverse of strataDirection: cosine-weighted u = sin^2 theta, uniform u = 1 - cos theta.
    const double u = layout.kind == StrataKind::CosineWeighted ? 1.0 - cosT * cosT : 1.0 - cosT;
    double phi = std::atan2(double(d.y()), double(d.x()));
    if (phi < 0.0) phi += 2.0 * M_PI;
    const int j = std::clamp(int(u * layout.M), 0, layout.M - 1), k = std::clamp(int(phi / (2.0 * M_PI) * layout.N), 0, layout.N - 1);
    return size_t(j) * size_t(layout.N) + size_t(k);
}

namespace {

/// The stratum a hole at (j, k) takes its content from: among the filled strata of the nearest ring that has
/// any (Chebyshev distance in (j, k), k wrapping) and the ring after it, the farthest one, since a hole is
/// most often background an occluder uncovered (the render cache's rule). Ties go to the first in scan
/// order, so the result is deterministic. -1: nothing is filled.
// trc's hole rule (docs/algorithms.md §1.5, step 5).
long holeSource(const HemisphereStrata &h, const std::vector<bool> &filled, int j, int k) {
    long from = -1;
    int firstRing = 0;
    const int maxRing = std::max(h.M, h.N);
    for (int r = 1; r <= maxRing && (firstRing == 0 || r <= firstRing + 1); ++r)
        for (int dj = -r; dj <= r; ++dj)
            for (int dk = -r; dk <= r; ++dk) {
                if (std::max(std::abs(dj), std::abs(dk)) != r || j + dj < 0 || j + dj >= h.M || 2 * std::abs(dk) > h.N) continue;
                const size_t i = h.index(j + dj, ((k + dk) % h.N + h.N) % h.N);
                if (!filled[i]) continue;
                if (firstRing == 0) firstRing = r;
                if (from < 0 || h.distance[i] > h.distance[size_t(from)]) from = long(i);
            }
    return from;
}

/// Fills every stratum not marked filled (radiance and distance) from its holeSource, the sources being the
/// strata filled before this pass.
void fillHoles(HemisphereStrata &h, const std::vector<bool> &filled) {
    for (int j = 0; j < h.M; ++j)
        for (int k = 0; k < h.N; ++k) {
            if (filled[h.index(j, k)]) continue;
            const long from = holeSource(h, filled, j, k);
            if (from < 0) continue; // nothing filled at all: stays black
            h.radiance[h.index(j, k)] = h.radiance[size_t(from)];
            h.distance[h.index(j, k)] = h.distance[size_t(from)];
        }
}

/// Writes a moved patch over the strata whose centres lie within its angular radius: strata no point landed
/// in (nearest patch wins; `empty` marks them), strata holding a surface 1.5x farther or a miss (the patch
/// moved in front of the background), and, for a patch that came at least 5% nearer (an approaching
/// occluder, seen larger than before), strata whose content is 5% farther.
// trc's splatting of moved patches (docs/algorithms.md §1.5, step 4).
void splat(HemisphereStrata &h, std::vector<bool> &filled, const std::vector<bool> &empty, const std::vector<Vector3f> &centres,
           const MovedStratum &m, const Point3f &pNext, const Frame &frameNext, float minDistance) {
    if (!m.hit || !(m.patchRadius > 0.0f)) return;
    const Vector3f local = frameNext.toLocal(m.next - pNext);
    const float d = std::max(local.norm(), minDistance);
    if (!(local.z() > 0.0f)) return;
    const bool approaching = d < 0.95f * m.distance;
    const Vector3f dir = local.normalized();
    const float rho = std::min(m.patchRadius / d, 0.5f); // angular radius, bounded to keep the search local
    const float cosRho = std::cos(rho);
    const StrataLayout layout = h.layout();
    const size_t centre = stratumOf(layout, dir);
    const int j0 = int(centre) / h.N, k0 = int(centre) % h.N;
    // Strata spans are at least 1/M in u and 2 pi/N in phi: a window of that many strata holds every candidate.
    const int dj = 1 + int(rho * float(h.M)), dk = std::min(h.N / 2, 1 + int(rho * float(h.N) / (2.0f * kPi) / std::max(0.05f, safeSqrt(1.0f - dir.z() * dir.z()))));
    for (int j = std::max(0, j0 - dj); j <= std::min(h.M - 1, j0 + dj); ++j)
        for (int k = k0 - dk; k <= k0 + dk; ++k) {
            const int kk = ((k % h.N) + h.N) % h.N;
            const size_t s = h.index(j, kk);
            if (s == centre || centres[s].dot(dir) < cosRho) continue;
            const bool write = empty[s] ? (!filled[s] || d < h.distance[s]) : d < (approaching ? 0.95f : 0.67f) * h.distance[s];
            if (!write) continue;
            h.radiance[s] = m.radiance;
            h.distance[s] = d;
            filled[s] = true;
        }
}

} // namespace

HemisphereStrata reprojectStrata(const StrataLayout &layout, const std::vector<MovedStratum> &moved, const Point3f &pNext, const Frame &frameNext,
                                 float minDistance) {
    HemisphereStrata h(layout.M, layout.N, layout.kind);
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<bool> filled(h.dirs.size(), false);
    std::vector<Vector3f> centres(h.dirs.size()); // the strata's centre directions, made once for every splat
    for (int j = 0; j < h.M; ++j)
        for (int k = 0; k < h.N; ++k) {
            centres[h.index(j, k)] = h.dirs[h.index(j, k)] = strataDirection(layout, j, k).cast<float>();
            h.distance[h.index(j, k)] = inf;
        }
    // Misses stay in their stratum, as light from infinitely far away.
    for (size_t i = 0; i < moved.size(); ++i)
        if (!moved[i].hit) {
            h.radiance[i] = moved[i].radiance;
            filled[i] = true;
        }
    for (const MovedStratum &m : moved) {
        if (!m.hit) continue;
        const Vector3f local = frameNext.toLocal(m.next - pNext);
        const float d = local.norm();
        if (!(local.z() > 0.0f) || !(d > 0.0f)) continue; // at or below the tangent plane at the next frame
        const Vector3f dir = local / d;
        const size_t s = stratumOf(layout, dir);
        const float dist = std::max(d, minDistance);
        if (filled[s] && !(dist < h.distance[s])) continue; // depth culling: the nearest point wins
        h.radiance[s] = m.radiance;
        h.distance[s] = dist;
        h.dirs[s] = dir;
        filled[s] = true;
    }
    const std::vector<bool> empty = [&] {
        std::vector<bool> e(filled.size());
        for (size_t i = 0; i < e.size(); ++i) e[i] = !filled[i];
        return e;
    }();
    for (const MovedStratum &m : moved) splat(h, filled, empty, centres, m, pNext, frameNext, minDistance);
    fillHoles(h, filled);
    return h;
}

Similarity objectStep(const Scene &scene, uint32_t object, int t) {
    const TransformTrack &track = scene.objects[object].track;
    return track.animated() ? track.eval(float(t + 1)) * track.eval(float(t)).inverse() : Similarity();
}

std::vector<MovedStratum> moveGather(const Scene &scene, const GatherTrace &trace, int t) {
    std::vector<MovedStratum> out(trace.hits.size());
    uint32_t stepObject = std::numeric_limits<uint32_t>::max(); // the object `step` is of: neighbouring hits mostly share one
    Similarity step;
    for (size_t i = 0; i < trace.hits.size(); ++i) {
        const Hit &h = trace.hits[i];
        out[i].radiance = trace.strata.radiance[i];
        if (!(h.t < std::numeric_limits<float>::infinity())) continue;
        out[i].hit = true;
        if (h.object != stepObject) {
            stepObject = h.object;
            step = objectStep(scene, h.object, t);
        }
        out[i].next = step.point(h.p);
        const Vector3f d = trace.strata.dirs[i];
        const StrataLayout layout = trace.strata.layout();
        out[i].distance = trace.strata.distance[i];
        out[i].patchRadius = float(trace.strata.distance[i] * std::sqrt(strataWeight(layout, d.cast<double>()) / M_PI));
    }
    return out;
}

} // namespace trc
