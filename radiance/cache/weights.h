// Irradiance cache weighting functions, free functions so they can be tested alone (docs/algorithms.md §5).
#pragma once

#include "core/util/enum_names.h"
#include "radiance/cache/record_support.h"

namespace trc {

/// A cache's weighting function (--weight).
enum class WeightKind { KappaMax, Ward };

/// kappa (KappaMax), ward.
const EnumNames<WeightKind> &weightKindNames();

/// sqrt(1 - cos 10 degrees), the normal divergence at which the kappa-max weight reaches zero for kappa = 1.
constexpr float kNormalTolerance = 0.12326f;

/// Tabellion & Lamorlette 2004 (as in Krivanek & Gautron's book):
/// w = 1 - kappa max(|p - p_i| / R_i, sqrt(1 - n.n_i) / sqrt(1 - cos 10deg)); records are used where w > 0.
/// A record of radius 0 (or NaN) weighs 0 everywhere, as does a NaN distance or normal, as in weightWard.
/// spread s: both terms divided by s, i.e. the weight at kappa / s (lookups: CacheSettings::lookupSpread; docs/algorithms.md §5.7).
float weightKappaMax(const Point3f &p, const Normal3f &n, const RecordSupport &r, float kappa, float spread = 1.0f);

/// Ward 1988: w = 1 / (|p - p_i| / R_i + sqrt(1 - n.n_i)), used where w > 1/a; returned
/// shifted as w - 1/a so that, as for weightKappaMax, a record is used where the value is > 0.
/// Capped at 1e6 (a query exactly on the record). A record of radius 0 (or NaN), or a NaN distance ratio or normal,
/// weighs 0 (never the cap).
/// spread s: both terms divided by s, which scales the weight by s and its threshold to 1/(a s) (§5.7).
float weightWard(const Point3f &p, const Normal3f &n, const RecordSupport &r, float accuracy, float spread = 1.0f);

/// Ward 1988's "in front" test: the record lies in front of p's tangent plane
/// (d = (p - p_i).(n + n_i)/2 < -0.05 R_i), so it sees light p does not.
bool inFront(const Point3f &p, const Normal3f &n, const RecordSupport &r);

/// Distance from a record within which its weight can be positive at spread s (the octree extent).
inline float recordReach(const RecordSupport &r, float kappa, float spread = 1.0f) { return spread * r.radius / kappa; }

} // namespace trc
