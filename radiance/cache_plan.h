// Which surfaces get what (simulate only the effects a scene calls for): per
// material, irradiance records (no glossy lobe), radiance records of the
// lowest SH order that represents its cosine-weighted lobe within the
// band-limit tolerance, or per-pixel sampling of its glossy term when no
// allowed order does. `trc info` prints the plan; radiance mode will follow it.
#pragma once

#include "core/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace trc {

enum class CacheKind { Irradiance, Radiance, Sampled };

struct PlanSettings {
    int maxOrder = 20;          ///< --sh-order: highest SH order (bands 0..n-1) radiance records may use. Default 20.
    double tolerance = 0.05;    ///< largest band-limit error a record may leave. Default 5%.
    /// --sh-order-policy fixed: every glossy material gets radiance records of order maxOrder, whatever its
    /// band-limit error (for studies of the order); default false (lowest adequate order, else sampled).
    bool fixedOrder = false;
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

/// The order of the radiance records: the highest order among the materials that use them (0: none do).
int radianceRecordOrder(const std::vector<MaterialPlan> &plan);

const char *cacheKindName(CacheKind kind);
nlohmann::json planToJson(const std::vector<MaterialPlan> &plan);

} // namespace trc
