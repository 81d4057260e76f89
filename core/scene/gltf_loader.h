// glTF 2.0 scenes (.gltf with its buffers, or .glb), read with tinygltf
// (docs/scene-format.md, "glTF"): the triangle meshes of every node of the
// default scene, the node hierarchy with its animations sampled at
// SceneOptions::fps into per-frame keys, metallic-roughness materials mapped to
// trc's ggx and emitter (docs/algorithms.md §7.6) with their textures (KHR_texture_transform, any TEXCOORD_n),
// the first perspective camera and KHR_lights_punctual point lights. Bad input is one InputError line naming
// the file and the JSON path ("scene.gltf: /accessors/3/count: ...").
#pragma once

#include "core/scene/scene.h"

#include <string>
#include <vector>

namespace trc {

struct MaterialFactory;

/// What one glTF file holds, in trc's terms. Material indices in objects index `materials`.
struct GltfContent {
    int frames = 1;            ///< frames of the animations' time range at the fps
    bool hasCamera = false;
    CameraTrack camera;
    float fov = 40.0f;         ///< horizontal, degrees
    int width = 256, height = 256;
    std::vector<Material> materials;
    std::vector<Object> objects;
    std::vector<PointLight> lights;
    std::vector<std::string> warnings;
    std::vector<std::string> notes; ///< what SceneOptions::defaultCamera and defaultLight added, one line each
    size_t skippedDegenerateTriangles = 0;
    uint64_t contentHash = 0;  ///< of the file and its buffers
};

/// Reads the glTF file at `path` (binary when it ends in .glb). With requireCamera (the file is the whole scene), a
/// file without a perspective camera is an error (with options.defaultCamera it gets one framing its bounds) and one
/// without lights or emitters gets a warning (with options.defaultLight, a point light). Throws InputError naming `path` and the JSON path at fault.
GltfContent loadGltf(const std::string &path, const MaterialFactory &materials, const SceneOptions &options, bool requireCamera);

/// Same, from the file's bytes; `path` names it in messages and anchors relative buffer URIs.
GltfContent parseGltf(const std::string &bytes, const std::string &path, const MaterialFactory &materials, const SceneOptions &options,
                      bool requireCamera);

/// A whole trc Scene from a glTF file (its camera required).
Scene gltfScene(const std::string &bytes, const std::string &path, const MaterialFactory &materials, const SceneOptions &options);

/// True for a path ending in .gltf or .glb (any case).
bool isGltfPath(const std::string &path);

} // namespace trc
