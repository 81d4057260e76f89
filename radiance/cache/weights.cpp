#include "radiance/cache/weights.h"

#include <cmath>

namespace trc {

const EnumNames<WeightKind> &weightKindNames() {
    static const EnumNames<WeightKind> names("weight", {{WeightKind::KappaMax, "kappa"}, {WeightKind::Ward, "ward"}});
    return names;
}

namespace {

/// The two terms both weights are built from, each divided by the spread s: the distance ratio |p - p_i| / R_i and the
/// normal term sqrt(1 - n.n_i). False (the record weighs 0) for a record of no radius (0, or NaN: no division by zero) and
/// where either term is NaN: a NaN must never read as "on the record" (Ward's cap would give it 1e6).
bool weightTerms(const Point3f &p, const Normal3f &n, const RecordSupport &r, float spread, float &distance, float &normal) {
    if (!(r.radius > 0.0f)) return false;
    distance = (p - r.p).norm() / (spread * r.radius);
    const float c = n.dot(r.n);
    normal = safeSqrt(1.0f - c) / spread;
    return !std::isnan(distance) && !std::isnan(c);
}

} // namespace

// Tabellion & Lamorlette 2004 (reconstructed; docs/algorithms.md §5.2):
// w = 1 - kappa max(|p - p_i| / R_i, sqrt(1 - n.n_i) / sqrt(1 - cos 10 deg)).
float weightKappaMax(const Point3f &p, const Normal3f &n, const RecordSupport &r, float kappa, float spread) {
    float ePI, normal;
    if (!weightTerms(p, n, r, spread, ePI, normal)) return 0.0f;
    return 1.0f - kappa * std::max(ePI, normal / kNormalTolerance);
}

// Ward et al. 1988 (docs/algorithms.md §5.3): w = 1 / (|p - p_i| / R_i + sqrt(1 - n.n_i)), used where w > 1/a;
// returned as w - 1/a, which is also the interpolation weight (trc's choice).
float weightWard(const Point3f &p, const Normal3f &n, const RecordSupport &r, float accuracy, float spread) {
    float distance, normal;
    if (!weightTerms(p, n, r, spread, distance, normal)) return 0.0f;
    const float e = distance + normal;
    const float w = e > 1e-6f ? 1.0f / e : 1e6f;
    return w - 1.0f / accuracy;
}

// Ward et al. 1988's in-front test (docs/algorithms.md §5.4): (p - p_i).(n + n_i)/2 < -0.05 R_i.
bool inFront(const Point3f &p, const Normal3f &n, const RecordSupport &r) {
    return (p - r.p).dot(0.5f * (n + r.n)) < -0.05f * r.radius;
}

} // namespace trc
