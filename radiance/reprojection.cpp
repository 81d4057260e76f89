#include "radiance/reprojection.h"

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

/// The filled stratum nearest to (j, k) in squared index distance (k wraps around), searched ring by ring;
/// among equally near ones the first in scan order wins, so the result is deterministic. -1: none.
long nearestFilled(const HemisphereStrata &h, const std::vector<bool> &filled, int j, int k) {
    long best = std::numeric_limits<long>::max(), from = -1;
    const int maxRing = std::max(h.M, h.N);
    for (int r = 1; r <= maxRing; ++r) {
        for (int dj = -r; dj <= r; ++dj)
            for (int dk = -r; dk <= r; ++dk) {
                if (std::max(std::abs(dj), std::abs(dk)) != r || j + dj < 0 || j + dj >= h.M || 2 * std::abs(dk) > h.N) continue;
                const size_t i = h.index(j + dj, ((k + dk) % h.N + h.N) % h.N);
                const long d2 = long(dj) * dj + long(dk) * dk;
                if (filled[i] && d2 < best) {
                    best = d2;
                    from = long(i);
                }
            }
        if (best <= long(r + 1) * (r + 1)) break; // every point of a later ring is at least (r + 1)^2 away
    }
    return from;
}

/// Fills every stratum not marked filled from the nearest filled one (radiance and distance).
void fillHoles(HemisphereStrata &h, const std::vector<bool> &filled) {
    for (int j = 0; j < h.M; ++j)
        for (int k = 0; k < h.N; ++k) {
            if (filled[h.index(j, k)]) continue;
            const long from = nearestFilled(h, filled, j, k);
            if (from < 0) continue; // nothing filled at all: stays black
            h.radiance[h.index(j, k)] = h.radiance[size_t(from)];
            h.distance[h.index(j, k)] = h.distance[size_t(from)];
        }
}

} // namespace

HemisphereStrata reprojectStrata(const StrataLayout &layout, const std::vector<MovedStratum> &moved, const Point3f &pNext, const Frame &frameNext,
                                 float minDistance) {
    HemisphereStrata h(layout.M, layout.N, layout.kind);
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<bool> filled(h.dirs.size(), false);
    for (int j = 0; j < h.M; ++j)
        for (int k = 0; k < h.N; ++k) {
            h.dirs[h.index(j, k)] = strataDirection(layout, j, k).cast<float>();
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
    fillHoles(h, filled);
    return h;
}

} // namespace trc
