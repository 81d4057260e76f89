#include "core/scene/obj_loader.h"
#include "core/scene/material_factory.h"

#include "core/util/content_hash.h"
#include "core/util/error.h"

#include <tiny_obj_loader.h>

#include <fstream>
#include <map>
#include <tuple>

namespace trc {

/// The 1-based line of the `faceIndex`-th face ('f' record) of an OBJ file,
/// so that an error can point at it; 0 when not found.
static size_t lineOfFace(const std::string &path, size_t faceIndex) {
    std::ifstream in(path);
    std::string line;
    size_t lineNo = 0, faces = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        const size_t p = line.find_first_not_of(" \t");
        if (p != std::string::npos && line[p] == 'f' && p + 1 < line.size() && (line[p + 1] == ' ' || line[p + 1] == '\t'))
            if (faces++ == faceIndex) return lineNo;
    }
    return 0;
}

[[noreturn]] static void failAtFace(const std::string &path, size_t face, const std::string &what) {
    const size_t line = lineOfFace(path, face);
    throw InputError(path + ": " + (line ? "line " + std::to_string(line) + ": " : std::string()) + what);
}

/// The hash of the OBJ file and of every MTL file its `mtllib` lines name (searched in mtlDir, as tinyobjloader does).
static uint64_t objFilesHash(const std::string &path, const std::string &mtlDir) {
    uint64_t h = kHashSeed;
    hashFile(path, h);
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        const size_t p = line.find_first_not_of(" \t");
        if (p == std::string::npos || line.compare(p, 7, "mtllib ") != 0) continue;
        std::string name = line.substr(p + 7);
        while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
        h = hashString(name, h);
        hashFile(mtlDir + name, h);
    }
    return h;
}

static Color3f toColor(const tinyobj::real_t c[3]) { return Color3f(c[0], c[1], c[2]); }

static MtlParameters mtlParameters(const tinyobj::material_t &m, const std::string &mtlDir) {
    MtlParameters p;
    p.name = m.name;
    auto resolved = [&](const std::string &name) { return name.empty() || name[0] == '/' ? name : mtlDir + name; };
    p.mapKd = resolved(m.diffuse_texname);
    p.mapKs = resolved(m.specular_texname);
    p.kd = toColor(m.diffuse).max(0.0f);
    p.ks = toColor(m.specular).max(0.0f);
    p.ke = toColor(m.emission).max(0.0f);
    p.shininess = m.shininess;
    return p;
}

ObjMesh loadObj(const std::string &path, const MaterialFactory &materials, TextureLibrary &textures) {
    {
        std::ifstream probe(path);
        if (!probe) throw InputError(path + ": cannot open OBJ file");
    }
    tinyobj::ObjReaderConfig config;
    config.triangulate = false; // fan-triangulated below, keeping the face -> line mapping
    config.vertex_color = false;
    const size_t slash = path.find_last_of('/');
    config.mtl_search_path = slash == std::string::npos ? "./" : path.substr(0, slash + 1);
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) {
        std::string err = reader.Error();
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        for (char &c : err) c = c == '\n' ? ' ' : c;
        throw InputError(path + ": " + (err.empty() ? std::string("cannot parse OBJ file") : err));
    }
    const tinyobj::attrib_t &attrib = reader.GetAttrib();
    const long nv = long(attrib.vertices.size() / 3), nn = long(attrib.normals.size() / 3), nt = long(attrib.texcoords.size() / 2);

    ObjMesh out;
    out.contentHash = objFilesHash(path, config.mtl_search_path);
    for (const tinyobj::material_t &m : reader.GetMaterials()) {
        MtlParameters mtl = mtlParameters(m, config.mtl_search_path);
        mtl.file = path;
        out.mtlMaterials.push_back(materials.fromMtl(mtl, textures));
    }

    std::map<std::tuple<int, int, int>, int> vertexOf; // (position, normal, texture coordinate index) -> mesh vertex
    auto vertex = [&](const tinyobj::index_t &idx, size_t face) {
        if (idx.vertex_index < 0 || idx.vertex_index >= nv)
            failAtFace(path, face, "face index " + std::to_string(idx.vertex_index + 1) + " out of range (" + std::to_string(nv) + " vertices)");
        if (idx.normal_index >= nn)
            failAtFace(path, face, "normal index " + std::to_string(idx.normal_index + 1) + " out of range (" + std::to_string(nn) + " normals)");
        if (idx.texcoord_index >= nt)
            failAtFace(path, face, "texture coordinate index " + std::to_string(idx.texcoord_index + 1) + " out of range (" + std::to_string(nt) + " coordinates)");
        const int ni = idx.normal_index, ti = idx.texcoord_index;
        auto [it, inserted] = vertexOf.try_emplace({idx.vertex_index, ni, ti}, int(out.mesh.positions.size()));
        if (inserted) {
            const float *v = &attrib.vertices[3 * size_t(idx.vertex_index)];
            out.mesh.positions.emplace_back(v[0], v[1], v[2]);
            // OBJ's v grows upward from the image's bottom; trc's (glTF's) downward from its top (docs/algorithms.md §7.8).
            const float *t = ti >= 0 ? &attrib.texcoords[2 * size_t(ti)] : nullptr;
            out.mesh.uvs.emplace_back(t ? Point2f(t[0], 1.0f - t[1]) : Point2f(Point2f::Zero()));
            if (ni >= 0) {
                const float *n = &attrib.normals[3 * size_t(ni)];
                out.mesh.normals.emplace_back(n[0], n[1], n[2]);
            } else {
                out.mesh.normals.emplace_back(0.0f, 0.0f, 0.0f); // "no normal": flat shading here
            }
        }
        return it->second;
    };

    bool anyNormal = false, anyTexcoord = false;
    size_t face = 0;
    for (const tinyobj::shape_t &shape : reader.GetShapes()) {
        size_t offset = 0;
        for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f, ++face) {
            const size_t count = shape.mesh.num_face_vertices[f];
            const int mat = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
            std::vector<int> v(count);
            for (size_t k = 0; k < count; ++k) {
                v[k] = vertex(shape.mesh.indices[offset + k], face);
                anyNormal = anyNormal || shape.mesh.indices[offset + k].normal_index >= 0;
                anyTexcoord = anyTexcoord || shape.mesh.indices[offset + k].texcoord_index >= 0;
            }
            offset += count;
            for (size_t k = 1; k + 1 < count; ++k) { // fan triangulation
                out.mesh.triangles.emplace_back(v[0], v[k], v[k + 1]);
                out.mesh.triangleMaterial.push_back(mat);
                const float area = out.mesh.area(out.mesh.triangles.size() - 1);
                if (!(area > 0.0f) || !std::isfinite(area)) {
                    out.mesh.triangles.pop_back();
                    out.mesh.triangleMaterial.pop_back();
                    ++out.skippedDegenerate;
                }
            }
        }
    }
    if (!anyNormal) out.mesh.normals.clear();
    if (!anyTexcoord) out.mesh.uvs.clear();
    if (out.mesh.triangles.empty())
        throw InputError(path + ": OBJ has no triangles" + (out.skippedDegenerate ? " (all " + std::to_string(out.skippedDegenerate) + " are degenerate)" : std::string()));
    return out;
}

void computeSmoothNormals(TriangleMesh &mesh) {
    mesh.normals.assign(mesh.positions.size(), Normal3f::Zero());
    for (const Eigen::Vector3i &t : mesh.triangles) {
        // The unnormalized cross product weights each face normal by its area.
        const Vector3f n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
        for (int k = 0; k < 3; ++k) mesh.normals[t[k]] += n;
    }
    for (Normal3f &n : mesh.normals) {
        const float len = n.norm();
        n = len > 0.0f ? Normal3f(n / len) : Normal3f::Zero();
    }
}

} // namespace trc
