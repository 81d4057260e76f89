// trc's materials for the scene loader (core/scene/material_factory.h): one
// reader per scene-file "type" (diffuse, phong, ggx, emitter; parameters and
// defaults in docs/scene-format.md and each BSDF's header) and the MTL mapping
// (Ke -> emitter, Ks/Ns -> phong, Kd -> diffuse), with the loaders that use them.
#pragma once

#include "core/scene/material_factory.h"
#include "core/scene/obj_loader.h"

namespace trc {

const MaterialFactory &materialTable();

/// core/scene's loaders with trc's materials.
inline Scene loadScene(const std::string &path, const SceneOptions &options = {}) { return loadScene(path, materialTable(), options); }
inline Scene parseScene(const std::string &jsonText, const std::string &path, const SceneOptions &options = {}) {
    return parseScene(jsonText, path, materialTable(), options);
}
inline ObjMesh loadObj(const std::string &path) {
    TextureLibrary textures;
    return loadObj(path, materialTable(), textures);
}

} // namespace trc
