#include "radiance/plan/effects.h"

#include <set>

namespace trc {

Effects analyzeEffects(const Scene &scene) {
    Effects e;
    std::set<int> used;
    for (const Object &o : scene.objects) {
        std::set<int> mats;
        for (size_t p = 0; p < o.primitiveCount(); ++p) mats.insert(o.materialOf(p));
        bool emits = false;
        for (int m : mats) emits = emits || scene.materials[size_t(m)].isEmitter();
        used.insert(mats.begin(), mats.end());
        e.areaEmitters += emits ? 1 : 0;
        if (o.track.animated()) {
            e.movingObjects.push_back(o.name);
            if (emits) e.movingEmitters.push_back(o.name);
        }
    }
    for (int m : used) {
        const Material &mat = scene.materials[size_t(m)];
        if (mat.bsdf && mat.bsdf->isGlossy()) e.glossyMaterials.push_back(mat.name);
    }
    e.pointLights = int(scene.lights.size());
    for (const PointLight &l : scene.lights) {
        e.movingPointLights += l.track.animated() ? 1 : 0;
        e.spotLights += l.spot ? 1 : 0;
    }
    e.cameraMoves = scene.camera.animated();
    return e;
}

nlohmann::json Effects::toJson() const {
    return {{"glossy", glossy()},
            {"glossy_materials", glossyMaterials},
            {"moving_objects", movingObjects},
            {"moving_emitters", movingEmitters},
            {"moving_point_lights", movingPointLights},
            {"camera_moves", cameraMoves},
            {"lights_move", lightsMove()},
            {"lighting_changes", lightingChanges()},
            {"area_emitters", areaEmitters},
            {"point_lights", pointLights},
            {"spot_lights", spotLights}};
}

} // namespace trc
