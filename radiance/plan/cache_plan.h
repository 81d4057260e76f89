// Which surfaces get what (simulate only the effects a scene calls for): per
// material, irradiance records (no glossy lobe), radiance records of the
// lowest SH order that represents its cosine-weighted lobe within the
// band-limit tolerance, or per-pixel sampling of its glossy term when no
// allowed order does. `trc info` prints the plan; radiance mode will follow it.
#pragma once

#include "core/scene/scene.h"
#include "core/util/enum_names.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace trc {

enum class CacheKind { Irradiance, Radiance, Sampled };

/// --sh-order-policy: the SH order of a glossy material's radiance records.
enum class ShOrderPolicy {
    Fixed,  ///< maxOrder for every glossy material, whatever its band-limit error
    Lowest, ///< each its lowest order within the tolerance up to maxOrder, else its glossy term sampled
};

/// fixed, lowest.
const EnumNames<ShOrderPolicy> &shOrderPolicyNames();

struct PlanSettings {
    /// --sh-order: the SH order (bands 0..n-1) of radiance records; with the lowest policy the highest they may
    /// use. Default 8 (tools/study, 2026-12-16: fixed order 8 is on the radiance + interpolated Pareto front of
    /// every glossy shipped scene, where lowest up to 20 is 1.0-2.8x slower or 1.2-3x less accurate).
    int maxOrder = 8;
    double tolerance = 0.05;    ///< lowest policy: largest band-limit error a record may leave. Default 5%.
    /// --sh-order-policy: fixed (default) gives every glossy material radiance records of order maxOrder,
    /// whatever its band-limit error (the records' error is smooth and beats sampling's noise); lowest gives
    /// each its lowest order within the tolerance up to maxOrder, else samples its glossy term per pixel.
    ShOrderPolicy policy = ShOrderPolicy::Fixed;
    double maxThetaDeg = 60.0;  ///< the error is the worst over theta_o = 0, 10, ..., this. Default 60 (as trc sh-table).
};

struct MaterialPlan {
    std::string material;
    int materialIndex = -1;       ///< into Scene::materials
    CacheKind kind = CacheKind::Irradiance;
    int order = 0;                ///< radiance records: the order; sampled: maxOrder
    double bandLimitError = 0.0;  ///< at that order, worst over theta_o and channels (0 for irradiance)
};

/// Worst band-limit error over theta_o in [0, maxThetaDeg] (10-degree steps) and channels, for orders 1..maxOrder.
std::vector<double> worstBandLimitErrors(const Bsdf &bsdf, int maxOrder, double maxThetaDeg);

/// The plan for every non-emitter material an object uses, in material order.
std::vector<MaterialPlan> planMaterials(const Scene &scene, const PlanSettings &settings);

/// True when radiance records can serve a textured material: a GGX whose sharpest lobe lies within the
/// roughness table's range (brdf/roughness_sh_table.h; docs/algorithms.md §7.8).
bool texturedRadianceCacheable(const Material &m);

/// The order of the radiance records: the highest order among the materials that use them (0: none do).
int radianceRecordOrder(const std::vector<MaterialPlan> &plan);

const char *cacheKindName(CacheKind kind);
nlohmann::json planToJson(const std::vector<MaterialPlan> &plan);

} // namespace trc
