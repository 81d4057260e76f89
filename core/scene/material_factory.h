// How the scene loader makes materials without knowing any BSDF (Tungsten's
// BsdfFactory): a table of readers, one per scene-file material "type", and the
// mapping of an OBJ file's MTL materials. brdf/ fills the table
// (brdf/material_table.h); core only consults it.
#pragma once

#include "core/scene/scene.h"
#include "core/scene/texture_library.h"

#include <functional>
#include <map>
#include <string>

namespace trc {

class JsonReader;

/// The parameters of one MTL material that trc reads (Kd, Ks, Ke, Ns), clamped to >= 0.
struct MtlParameters {
    std::string name;
    Color3f kd = Color3f::Zero(), ks = Color3f::Zero(), ke = Color3f::Zero();
    float shininess = 0.0f; ///< Ns; 0 when the file has none
    std::string mapKd, mapKs; ///< map_Kd and map_Ks image paths (resolved against the MTL file's folder); empty when none
    std::string file;         ///< the MTL file, for messages
};

struct MaterialFactory {
    /// Reads one entry of the scene's "materials" block (type and name are set by the caller), its textures
    /// from `textures`; throws InputError through the reader, naming the file and key.
    using Reader = std::function<Material(const JsonReader &, TextureLibrary &textures)>;
    std::map<std::string, Reader> readers;                                      ///< by "type"
    std::function<Material(const MtlParameters &, TextureLibrary &textures)> fromMtl; ///< an OBJ's MTL material
    /// "a, b, c": the types readers knows, for messages.
    std::string knownTypes() const;
};

} // namespace trc
