// The effects a scene calls for (simulate only what a scene needs): glossy
// materials need radiance (SH) records, anything that moves besides the camera
// needs temporal record updates, and so on. `trc info` prints this and every
// run records it in stats.json.
#pragma once

#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace trc {

struct Effects {
    std::vector<std::string> glossyMaterials;  ///< materials with a view-dependent lobe
    std::vector<std::string> movingObjects;    ///< objects whose transform changes
    std::vector<std::string> movingEmitters;   ///< moving objects that carry an emitter material
    int movingPointLights = 0;  ///< point and spot lights whose track changes
    bool cameraMoves = false;
    int areaEmitters = 0;  ///< objects with an emitter material
    int pointLights = 0;   ///< point and spot lights
    int spotLights = 0;    ///< of which spots

    bool glossy() const { return !glossyMaterials.empty(); }
    bool lightsMove() const { return !movingEmitters.empty() || movingPointLights > 0; }
    /// Indirect light can change between frames: objects or lights move (a
    /// moving camera alone leaves incoming radiance where it was).
    bool lightingChanges() const { return !movingObjects.empty() || movingPointLights > 0; }
    bool hasLight() const { return areaEmitters > 0 || pointLights > 0; }

    nlohmann::json toJson() const;
};

Effects analyzeEffects(const Scene &scene);

} // namespace trc
