// Wavefront OBJ loading with tinyobjloader: polygons fan-triangulated, vertex
// normals kept when present, degenerate triangles skipped and counted, MTL
// materials made by the factory's MTL mapping (brdf/material_table.cpp).
#pragma once

#include "core/scene/scene.h"

#include <string>
#include <vector>

namespace trc {

struct MaterialFactory;
class TextureLibrary;

struct ObjMesh {
    TriangleMesh mesh;                 ///< triangleMaterial indexes mtlMaterials, -1 where a face has none
    std::vector<Material> mtlMaterials;
    size_t skippedDegenerate = 0;
    uint64_t contentHash = 0;          ///< of the OBJ file and the MTL files it names (core/util/content_hash.h)
};

/// Loads `path`; throws InputError "PATH: line N: ..." (or "PATH: ...") on a
/// missing or unreadable file, a face index out of range, or no triangles.
/// Texture coordinates become TriangleMesh::uvs (v flipped to trc's convention); MTL textures come from `textures`.
ObjMesh loadObj(const std::string &path, const MaterialFactory &materials, TextureLibrary &textures);

/// Area-weighted smooth vertex normals (replaces mesh.normals).
void computeSmoothNormals(TriangleMesh &mesh);

} // namespace trc
