// The scene description read from a JSON file (docs/scene-format.md): camera,
// materials, objects with their keyframed transforms, point and spot lights and the
// optional render defaults. Everything is in model space; Accel places the
// objects for a given frame.
#pragma once

#include "core/image/texture.h"
#include "core/scene/animation.h"
#include "core/scene/textured_bsdf.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trc {

/// A cut-out (glTF's alpha MASK): the surface is absent where its coverage, `factor` times the texture's alpha,
/// is below `cutoff` (docs/algorithms.md §7.8).
struct Cutout {
    std::shared_ptr<const Texture> texture; ///< null: `factor` everywhere
    TextureSampler sampler;
    float factor = 1.0f, cutoff = 0.5f;
    bool removes(const Point2f &uv) const { return factor * (texture ? texture->sample(uv, sampler)[3] : 1.0f) < cutoff; }
};

/// A tangent-space normal map (glTF's normalTexture): the texel's (x, y, z) = (2 t - 1)(scale, scale, 1) in the
/// frame of the surface's u tangent T, B = N x T and its normal N (docs/algorithms.md §7.8).
struct NormalMap {
    std::shared_ptr<const Texture> texture;
    TextureSampler sampler;
    float scale = 1.0f;
    /// The mapped unit normal at uv for unit normal n and world tangent dpdu (not parallel to n), else n.
    Normal3f apply(const Point2f &uv, const Normal3f &n, const Vector3f &dpdu) const;
};

struct Material {
    std::string name;
    std::string type;                    ///< "diffuse", "phong", "ggx" or "emitter"
    /// null for emitters (they reflect nothing). A textured material's planning BSDF: its textures'
    /// brightest colours with their sharpest lobe (docs/algorithms.md §7.8); shading uses `textured`.
    std::shared_ptr<const Bsdf> bsdf;
    std::shared_ptr<const TexturedBsdf> textured; ///< the BSDF at each surface point; null for a uniform material
    Color3f radiance = Color3f::Zero();  ///< emitted radiance, front side only (times the emission texture's texel)
    std::shared_ptr<const Texture> emission; ///< an emitter's texture (linear RGB); null: `radiance` everywhere
    TextureSampler emissionSampler;
    std::optional<Cutout> cutout;           ///< where the surface is absent; none: it is everywhere
    std::optional<NormalMap> normalMap;     ///< perturbs the shading normal of a mesh with texture coordinates
    bool isEmitter() const { return bsdf == nullptr; }
    /// The radiance emitted at texture coordinates uv: `radiance` times the emission texel (docs/algorithms.md §7.8).
    Color3f radianceAt(const Point2f &uv) const {
        return emission ? Color3f(radiance * emission->sample(uv, emissionSampler).head<3>()) : radiance;
    }
};

/// An indexed triangle mesh in model space.
struct TriangleMesh {
    std::vector<Point3f> positions;
    std::vector<Normal3f> normals;            ///< per vertex, or empty for flat shading
    std::vector<Point2f> uvs;                 ///< texture coordinates per vertex (glTF's convention, v down), or empty
    std::vector<Eigen::Vector3i> triangles;
    std::vector<int> triangleMaterial;        ///< per triangle, index into Scene::materials
    float area(size_t tri) const;
    /// Texture coordinates at barycentrics (b1, b2) of triangle `tri` (Embree's u, v); zero without uvs.
    Point2f uvAt(size_t tri, float b1, float b2) const;
};

struct Sphere {
    Point3f center = Point3f::Zero();
    float radius = 1.0f;
};

struct Object {
    std::string name;
    bool isSphere = false;
    TriangleMesh mesh;  ///< when !isSphere
    Sphere sphere;      ///< when isSphere
    int material = -1;  ///< the sphere's material; meshes carry theirs per triangle
    TransformTrack track;

    size_t primitiveCount() const { return isSphere ? 1 : mesh.triangles.size(); }
    int materialOf(size_t prim) const { return isSphere ? material : mesh.triangleMaterial[prim]; }
};

/// A spot light's cone (docs/algorithms.md §8.5): full intensity within beamWidth of the axis, falling off linearly in
/// the angle to zero at cutoffAngle (Mitsuba 3's spot emitter).
struct SpotCone {
    Vector3f direction = -Vector3f::UnitZ(); ///< the axis, unit, in model space: the light's track turns it
    float beamWidth = 0.0f;                  ///< radians, in [0, cutoffAngle]
    float cutoffAngle = 0.0f;                ///< radians, in (0, pi]
};

/// A point light, or a spot light when it has a cone.
struct PointLight {
    Point3f position = Point3f::Zero();
    Color3f intensity = Color3f::Zero(); ///< radiant intensity per channel (W/sr); a spot's on its axis
    TransformTrack track;                ///< applied to position and to a spot's direction
    std::optional<SpotCone> spot;        ///< none: a point light, the same intensity in every direction
};

/// A light as a trc JSON scene writes it (docs/scene-format.md, "Lights"), placed by `at`: trc info and trc export.
nlohmann::json lightToJson(const PointLight &light, const Similarity &at);

struct Scene {
    std::string path;   ///< the scene file as given
    std::string name;   ///< file stem, e.g. "cornell-box"
    int frames = 1;
    int width = 256, height = 256;
    float fov = 40.0f;  ///< horizontal, degrees
    CameraTrack camera;
    std::vector<Material> materials;
    std::vector<Object> objects;
    std::vector<PointLight> lights;
    nlohmann::json renderDefaults = nlohmann::json::object(); ///< the optional "render" block
    size_t skippedDegenerateTriangles = 0;
    std::vector<std::string> warnings; ///< one line each, for stderr
    std::vector<std::string> notes;    ///< what a loader added that the file lacks (a default camera or light), one line each
    /// Hash of the scene file's text and of every OBJ and MTL file it reads (core/util/content_hash.h): checkpoints refuse another.
    uint64_t contentHash = 0;

    size_t triangleCount() const;
};

struct MaterialFactory;

/// What the loaders need beyond the file: how glTF animations become frames (core/scene/gltf_loader.h).
struct SceneOptions {
    double fps = 24.0;       ///< glTF animations are sampled at this rate: frame f is time t0 + f / fps
    std::string camera;      ///< a glTF scene's camera by name (camera or node); empty: the first perspective one
    bool defaultCamera = false; ///< a glTF scene without a perspective camera gets one framing its bounds (docs/scene-format.md, "glTF")
    bool defaultLight = false;  ///< a glTF scene without lights and emitters gets one point light (docs/scene-format.md, "glTF")
};

/// Reads and validates a scene, making its materials with `materials` (brdf/material_table.h
/// has trc's): a trc JSON scene, or a glTF 2.0 file (.gltf, .glb; core/scene/gltf_loader.h).
/// Throws InputError with one line naming the file (and OBJ or glTF file) and the key, JSON path or line at fault.
Scene loadScene(const std::string &path, const MaterialFactory &materials, const SceneOptions &options = {});

/// Same, from JSON text; `path` names the file in messages and anchors relative OBJ and glTF paths.
Scene parseScene(const std::string &jsonText, const std::string &path, const MaterialFactory &materials, const SceneOptions &options = {});

} // namespace trc
