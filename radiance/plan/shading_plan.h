// What the cache modes do at each material, prepared once per job: the cache
// kind (from the radiance-mode plan, or irradiance everywhere in diffuse
// mode), the BRDF SH table of every material shaded from radiance records, and
// the radiance records' order and border-integral table.
#pragma once

#include "brdf/brdf_sh_table.h"
#include "brdf/roughness_sh_table.h"
#include "radiance/plan/cache_plan.h"
#include "radiance/irradiance/irradiance_gather.h"
#include "radiance/glossy/sh_gradient.h"

#include <vector>

namespace trc {

struct ShadingPlan {
    std::vector<CacheKind> kind;        ///< per Scene::materials index
    std::vector<BrdfShTable> tables;    ///< per material index; order 0 unless kind is Radiance (and the material uniform)
    std::vector<int> order;             ///< per material index: the SH order of its radiance lookups; 0 unless Radiance
    RoughnessShTable roughness;         ///< textured radiance materials' lobes over GGX roughness (order 0: none)
    int radianceOrder = 0;              ///< of the radiance records (0: the job has none)
    ShBorderTable borders;              ///< of the radiance records' strata
    bool any(CacheKind k) const;
};

/// Diffuse mode: irradiance records at every material; glossy lobes get no indirect light.
ShadingPlan diffuseShadingPlan(const Scene &scene);

/// Radiance mode: the plan's kinds; BRDF tables at each radiance material's own order (built in parallel),
/// records of the highest of those orders gathered on radianceStrata(gather, order).
ShadingPlan radianceShadingPlan(const Scene &scene, const std::vector<MaterialPlan> &plan, const GatherSettings &gather);

} // namespace trc
