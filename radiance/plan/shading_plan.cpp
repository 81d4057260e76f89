#include "radiance/plan/shading_plan.h"

#include "radiance/glossy/radiance_gather.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace trc {

bool ShadingPlan::any(CacheKind k) const { return std::find(kind.begin(), kind.end(), k) != kind.end(); }

ShadingPlan diffuseShadingPlan(const Scene &scene) {
    ShadingPlan s;
    s.kind.assign(scene.materials.size(), CacheKind::Irradiance);
    s.tables.resize(scene.materials.size());
    s.order.assign(scene.materials.size(), 0);
    return s;
}

ShadingPlan radianceShadingPlan(const Scene &scene, const std::vector<MaterialPlan> &plan, const GatherSettings &gather) {
    ShadingPlan s = diffuseShadingPlan(scene);
    int texturedOrder = 0;
    for (const MaterialPlan &p : plan) {
        s.kind[size_t(p.materialIndex)] = p.kind;
        if (p.kind != CacheKind::Radiance) continue;
        s.order[size_t(p.materialIndex)] = p.order;
        if (scene.materials[size_t(p.materialIndex)].textured) texturedOrder = std::max(texturedOrder, p.order);
    }
    tbb::parallel_for(size_t(0), plan.size(), [&](size_t i) {
        const Material &m = scene.materials[size_t(plan[i].materialIndex)];
        if (plan[i].kind == CacheKind::Radiance && !m.textured) s.tables[size_t(plan[i].materialIndex)] = buildBrdfShTable(*m.bsdf, plan[i].order);
    });
    // One table over roughness for every textured material (docs/algorithms.md §2.3.1); it builds its nodes in parallel.
    if (texturedOrder > 0) s.roughness = buildRoughnessShTable(texturedOrder);
    s.radianceOrder = radianceRecordOrder(plan);
    if (s.radianceOrder > 0) s.borders = makeShBorderTable(radianceStrata(gather, s.radianceOrder), s.radianceOrder);
    return s;
}

} // namespace trc
