#include "radiance/plan/cache_plan.h"

#include "brdf/brdf_sh_table.h"
#include "brdf/ggx.h"
#include "brdf/roughness_sh_table.h"

#include <set>

namespace trc {

const EnumNames<ShOrderPolicy> &shOrderPolicyNames() {
    static const EnumNames<ShOrderPolicy> names("policy", {{ShOrderPolicy::Fixed, "fixed"}, {ShOrderPolicy::Lowest, "lowest"}});
    return names;
}

std::vector<double> worstBandLimitErrors(const Bsdf &bsdf, int maxOrder, double maxThetaDeg) {
    std::vector<double> worst(size_t(maxOrder), 0.0);
    for (double deg = 0.0; deg <= maxThetaDeg + 1e-9; deg += 10.0) {
        const BrdfShLobe lobe = projectBrdfLobe(bsdf, maxOrder, deg * M_PI / 180.0);
        for (int n = 1; n <= maxOrder; ++n) worst[size_t(n - 1)] = std::max(worst[size_t(n - 1)], lobe.bandLimitErr[size_t(n - 1)].maxCoeff());
    }
    return worst;
}

bool texturedRadianceCacheable(const Material &m) {
    // The planning BSDF holds the sharpest lobe the textures give (docs/algorithms.md §7.8).
    const auto *g = dynamic_cast<const GGX *>(m.bsdf.get());
    return g && double(g->alpha()) >= RoughnessShOptions().alphaMin;
}

// The cache plan of docs/algorithms.md §2.6: policies fixed and lowest. A textured material's band-limit error is
// its planning BSDF's: its brightest colours with its sharpest lobe.
std::vector<MaterialPlan> planMaterials(const Scene &scene, const PlanSettings &settings) {
    std::set<int> used;
    for (const Object &o : scene.objects)
        for (size_t p = 0; p < o.primitiveCount(); ++p) used.insert(o.materialOf(p));
    std::vector<MaterialPlan> plan;
    for (int m : used) {
        const Material &mat = scene.materials[size_t(m)];
        if (mat.isEmitter()) continue;
        MaterialPlan mp;
        mp.material = mat.name;
        mp.materialIndex = m;
        if (mat.bsdf->isGlossy()) {
            const std::vector<double> err = worstBandLimitErrors(*mat.bsdf, settings.maxOrder, settings.maxThetaDeg);
            mp.kind = CacheKind::Sampled;
            mp.order = settings.maxOrder;
            mp.bandLimitError = err.back();
            const bool fixed = settings.policy == ShOrderPolicy::Fixed;
            // A textured material's lobe changes over its surface: radiance records serve it only through the table
            // over GGX roughness, within its range (docs/algorithms.md §2.3.1, §7.8); else its glossy term is sampled.
            const bool cacheable = !mat.textured || texturedRadianceCacheable(mat);
            if (fixed && cacheable) mp.kind = CacheKind::Radiance;
            for (int n = 1; n <= settings.maxOrder && !fixed && cacheable; ++n)
                if (err[size_t(n - 1)] <= settings.tolerance) { // the lowest order that is good enough
                    mp.kind = CacheKind::Radiance;
                    mp.order = n;
                    mp.bandLimitError = err[size_t(n - 1)];
                    break;
                }
        }
        plan.push_back(mp);
    }
    return plan;
}

int radianceRecordOrder(const std::vector<MaterialPlan> &plan) {
    int order = 0;
    for (const MaterialPlan &p : plan)
        if (p.kind == CacheKind::Radiance) order = std::max(order, p.order);
    return order;
}

const char *cacheKindName(CacheKind kind) {
    switch (kind) {
    case CacheKind::Irradiance: return "irradiance";
    case CacheKind::Radiance: return "radiance";
    case CacheKind::Sampled: return "sampled";
    }
    return "?";
}

nlohmann::json planToJson(const std::vector<MaterialPlan> &plan) {
    nlohmann::json out = nlohmann::json::array();
    for (const MaterialPlan &p : plan)
        out.push_back({{"material", p.material}, {"cache", cacheKindName(p.kind)}, {"order", p.order}, {"band_limit_error", p.bandLimitError}});
    return out;
}

} // namespace trc
