#include "core/scene/scene.h"

#include "core/util/content_hash.h"
#include "core/util/error.h"
#include "core/util/json_reader.h"
#include "core/scene/gltf_loader.h"
#include "core/scene/material_factory.h"
#include "core/scene/texture_library.h"
#include "core/scene/obj_loader.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

namespace trc {

float TriangleMesh::area(size_t tri) const {
    const Eigen::Vector3i &t = triangles[tri];
    return 0.5f * (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]).norm();
}

size_t Scene::triangleCount() const {
    size_t n = 0;
    for (const Object &o : objects) n += o.isSphere ? 0 : o.mesh.triangles.size();
    return n;
}

nlohmann::json lightToJson(const PointLight &light, const Similarity &at) {
    auto vec = [](const Vector3f &v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
    nlohmann::json j = {{"type", light.spot ? "spot" : "point"}, {"position", vec(at.point(light.position))}, {"intensity", vec(light.intensity)}};
    if (light.spot) {
        j["direction"] = vec(at.vector(light.spot->direction).normalized());
        // Degrees in float, the inverse of degToRad: the degrees a scene gave come back as written (or within an ulp).
        j["beam_width"] = light.spot->beamWidth / (kPi / 180.0f);
        j["cutoff_angle"] = light.spot->cutoffAngle / (kPi / 180.0f);
    }
    return j;
}

Point2f TriangleMesh::uvAt(size_t tri, float b1, float b2) const {
    if (uvs.empty()) return Point2f::Zero();
    const Eigen::Vector3i &t = triangles[tri];
    return (1.0f - b1 - b2) * uvs[size_t(t[0])] + b1 * uvs[size_t(t[1])] + b2 * uvs[size_t(t[2])];
}

Normal3f NormalMap::apply(const Point2f &uv, const Normal3f &n, const Vector3f &dpdu) const {
    const Vector3f t = dpdu - n * n.dot(dpdu);
    const float len = t.norm();
    if (!(len > 1e-12f) || !std::isfinite(len)) return n;
    const Vector3f T = t / len, B = n.cross(T);
    const Texel c = texture->sample(uv, sampler);
    // glTF 2.0 normalTexture: n' = normalize(T x + B y + N z), (x, y, z) = (2 c - 1)(scale, scale, 1) (docs/algorithms.md §7.8).
    const Vector3f m = T * ((2.0f * c[0] - 1.0f) * scale) + B * ((2.0f * c[1] - 1.0f) * scale) + n * (2.0f * c[2] - 1.0f);
    const float ml = m.norm();
    return ml > 1e-6f && std::isfinite(ml) ? Normal3f(m / ml) : n;
}

namespace {

// ---- Keyframes

template <class Key> void sortAndCheckKeys(std::vector<Key> &keys, const JsonReader &arr) {
    std::vector<size_t> order(keys.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return keys[a].frame < keys[b].frame; });
    std::vector<Key> sorted;
    for (size_t i = 0; i < order.size(); ++i) {
        if (i > 0 && keys[order[i]].frame == keys[order[i - 1]].frame)
            arr[order[i]].at("frame").fail("duplicate key frame " + std::to_string(keys[order[i]].frame));
        sorted.push_back(keys[order[i]]);
    }
    keys = std::move(sorted);
}

TransformTrack readTransformKeys(const JsonReader &arr) {
    TransformTrack track;
    for (size_t i = 0; i < arr.size(); ++i) {
        const JsonReader k = arr[i];
        k.expectObject({"frame", "translate", "rotate", "scale"});
        TransformKey key;
        key.frame = k.at("frame").number();
        if (auto t = k.find("translate")) key.value.translate = t->vec3();
        if (auto r = k.find("rotate")) {
            if (!r->json().is_array() || r->json().size() != 4) r->fail("expected [axis x, axis y, axis z, angle in degrees]");
            const Vector3f axis((*r)[0].number(), (*r)[1].number(), (*r)[2].number());
            if (!(axis.norm() > 0.0f)) r->fail("rotation axis must be non-zero");
            key.value.rotation = Quaternionf(Eigen::AngleAxisf(degToRad((*r)[3].number()), axis.normalized()));
        }
        key.value.scale = k.positive("scale", 1.0f);
        track.keys.push_back(key);
    }
    sortAndCheckKeys(track.keys, arr);
    return track;
}

void readCamera(const JsonReader &cam, Scene &scene) {
    cam.expectObject({"resolution", "fov", "keys"});
    if (auto r = cam.find("resolution")) {
        if (!r->json().is_array() || r->json().size() != 2) r->fail("expected [width, height]");
        scene.width = (*r)[0].integer();
        scene.height = (*r)[1].integer();
        if (scene.width < 1 || scene.height < 1) r->fail("resolution must be at least 1x1");
        if (scene.width > 16384 || scene.height > 16384) r->fail("resolution above 16384");
    }
    if (auto f = cam.find("fov")) {
        scene.fov = f->number();
        if (!(scene.fov > 0.0f && scene.fov < 180.0f)) f->fail("fov must be in (0, 180) degrees (got " + std::to_string(scene.fov) + ")");
    }
    const JsonReader keys = cam.at("keys");
    if (keys.size() == 0) keys.fail("camera needs at least one key");
    for (size_t i = 0; i < keys.size(); ++i) {
        const JsonReader k = keys[i];
        k.expectObject({"frame", "eye", "target", "up"});
        CameraKey key;
        key.frame = k.number("frame", 0.0f);
        key.eye = k.at("eye").vec3();
        key.target = k.at("target").vec3();
        if (auto up = k.find("up")) key.up = up->vec3();
        const Vector3f fwd = key.target - key.eye;
        if (!(fwd.norm() > 0.0f)) k.fail("eye and target coincide");
        if (!(fwd.normalized().cross(key.up).norm() > 1e-6f)) k.fail("up is zero or parallel to the view direction");
        scene.camera.keys.push_back(key);
    }
    sortAndCheckKeys(scene.camera.keys, keys);
}

/// A material's "normal_map": a texture entry (linear) with "scale" (docs/scene-format.md).
NormalMap readNormalMap(const JsonReader &v, TextureLibrary &textures) {
    v.expectObject({"texture", "scale", "wrap", "filter", "uv_transform"});
    nlohmann::json entry = v.json(); // its "scale" is the map's, any number (glTF's), not a texture's factor
    entry.erase("scale");
    const TextureEntry e = readTextureEntry(JsonReader(entry, v.file(), v.path()), false, textures);
    NormalMap out;
    out.texture = e.texture;
    out.sampler = e.sampler;
    out.scale = v.number("scale", 1.0f);
    return out;
}

/// A material's "cutout": a coverage number, or a texture entry (its alpha channel) with "cutoff" (docs/scene-format.md).
Cutout readCutout(const JsonReader &c, TextureLibrary &textures) {
    Cutout out;
    if (!c.json().is_object()) {
        out.factor = c.number();
        return out;
    }
    c.expectObject({"texture", "scale", "cutoff", "wrap", "filter", "uv_transform"});
    const TextureEntry e = readTextureEntry(c, false, textures);
    out.texture = e.texture;
    out.sampler = e.sampler;
    out.factor = e.scale[0];
    out.cutoff = c.number("cutoff", 0.5f);
    if (!(out.cutoff >= 0.0f && out.cutoff <= 1.0f)) c.at("cutoff").fail("must be in [0, 1]");
    return out;
}

// ---- Shapes

TriangleMesh quadMesh(const JsonReader &q) {
    q.expectObject({"origin", "edge_u", "edge_v"});
    const Point3f o = q.at("origin").vec3();
    const Vector3f u = q.at("edge_u").vec3(), v = q.at("edge_v").vec3();
    if (!(u.cross(v).norm() > 0.0f)) q.fail("quad has zero area (edge_u and edge_v are parallel or zero)");
    TriangleMesh m;
    m.positions = {o, o + u, o + u + v, o + v};
    m.uvs = {Point2f(0, 0), Point2f(1, 0), Point2f(1, 1), Point2f(0, 1)}; // u along edge_u, v along edge_v
    m.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)}; // counter-clockwise about u x v
    return m;
}

Sphere readSphere(const JsonReader &s) {
    s.expectObject({"center", "radius"});
    Sphere sp;
    if (auto c = s.find("center")) sp.center = c->vec3();
    sp.radius = s.at("radius").positive();
    return sp;
}

std::string directoryOf(const std::string &path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

struct Context {
    Scene &scene;
    const MaterialFactory &materials;
    std::map<std::string, int> materialIndex;
    std::string baseDir;
    std::vector<std::string> *warnings;
    const SceneOptions &options;
    TextureLibrary textures{};
};

void readMesh(const JsonReader &o, const JsonReader &meshKey, Object &obj, Context &ctx, bool hasMaterial) {
    const std::string rel = meshKey.string();
    const std::string objPath = !rel.empty() && rel[0] == '/' ? rel : ctx.baseDir + rel; // absolute paths stay as they are
    ObjMesh loaded;
    try {
        loaded = loadObj(objPath, ctx.materials, ctx.textures);
    } catch (const InputError &e) {
        meshKey.fail(e.what());
    }
    obj.mesh = std::move(loaded.mesh);
    ctx.scene.contentHash = hashBytes(&loaded.contentHash, sizeof loaded.contentHash, ctx.scene.contentHash);
    if (hasMaterial) {
        std::fill(obj.mesh.triangleMaterial.begin(), obj.mesh.triangleMaterial.end(), obj.material);
    } else {
        // No "material": the OBJ's MTL materials, named "object/mtl".
        std::vector<int> remap;
        for (Material &m : loaded.mtlMaterials) {
            m.name = obj.name + "/" + m.name;
            remap.push_back(int(ctx.scene.materials.size()));
            ctx.scene.materials.push_back(m);
        }
        for (int &m : obj.mesh.triangleMaterial) {
            if (m < 0 || m >= int(remap.size())) o.fail("object has no 'material' and its OBJ " + objPath + " has faces without an MTL material");
            m = remap[size_t(m)];
        }
    }
    if (loaded.skippedDegenerate > 0) {
        ctx.scene.skippedDegenerateTriangles += loaded.skippedDegenerate;
        ctx.warnings->push_back(meshKey.file() + ": " + meshKey.path() + ": " + objPath + ": skipped " +
                                std::to_string(loaded.skippedDegenerate) + " degenerate triangles");
    }
    if (auto smooth = o.find("smooth"); smooth && smooth->boolean() && obj.mesh.normals.empty()) computeSmoothNormals(obj.mesh);
}

Object readObject(const JsonReader &o, Context &ctx) {
    o.expectObject({"name", "mesh", "sphere", "quad", "material", "keys", "smooth"});
    Object obj;
    obj.name = o.at("name").string();
    const int shapes = int(o.has("mesh")) + int(o.has("sphere")) + int(o.has("quad"));
    if (shapes != 1) o.fail("an object needs exactly one of 'mesh', 'sphere' or 'quad'");
    const auto matKey = o.find("material");
    if (matKey) {
        const std::string name = matKey->string();
        auto it = ctx.materialIndex.find(name);
        if (it == ctx.materialIndex.end()) matKey->fail("undefined material '" + name + "'");
        obj.material = it->second;
    } else if (!o.has("mesh")) {
        o.at("material"); // fails: only meshes may take their materials from MTL
    }
    if (auto s = o.find("sphere")) {
        obj.isSphere = true;
        obj.sphere = readSphere(*s);
    } else if (auto q = o.find("quad")) {
        obj.mesh = quadMesh(*q);
        obj.mesh.triangleMaterial.assign(obj.mesh.triangles.size(), obj.material);
    } else {
        readMesh(o, o.at("mesh"), obj, ctx, matKey.has_value());
    }
    if (auto k = o.find("keys")) obj.track = readTransformKeys(*k);
    return obj;
}

/// {"name": N, "gltf": FILE, "lights": bool}: the glTF file's meshes as objects "N/node", its materials as "N/material"
/// and, unless "lights" is false, its point and spot lights (docs/scene-format.md, "glTF in a JSON scene").
void readGltfObject(const JsonReader &o, Context &ctx, std::map<std::string, size_t> &seen) {
    o.expectObject({"name", "gltf", "lights"});
    const std::string name = o.at("name").string();
    const JsonReader file = o.at("gltf");
    const std::string rel = file.string();
    const std::string gltfPath = !rel.empty() && rel[0] == '/' ? rel : ctx.baseDir + rel;
    const bool lights = o.has("lights") ? o.at("lights").boolean() : true;
    GltfContent g;
    try {
        g = loadGltf(gltfPath, ctx.materials, ctx.options, false);
    } catch (const InputError &e) {
        file.fail(e.what());
    }
    const int offset = int(ctx.scene.materials.size());
    for (Material &m : g.materials) {
        m.name = name + "/" + m.name;
        ctx.scene.materials.push_back(std::move(m));
    }
    for (Object &obj : g.objects) {
        obj.name = name + "/" + obj.name;
        for (int &m : obj.mesh.triangleMaterial) m += offset;
        if (!seen.emplace(obj.name, seen.size()).second) o.at("name").fail("duplicate object name '" + obj.name + "'");
        ctx.scene.objects.push_back(std::move(obj));
    }
    if (lights)
        for (PointLight &l : g.lights) ctx.scene.lights.push_back(std::move(l));
    for (const std::string &w : g.warnings) ctx.warnings->push_back(o.file() + ": " + file.path() + ": " + w);
    ctx.scene.skippedDegenerateTriangles += g.skippedDegenerateTriangles;
    ctx.scene.contentHash = hashBytes(&g.contentHash, sizeof g.contentHash, ctx.scene.contentHash);
}

/// A spot's cone: "direction" or "target" (exactly one) and the angles in degrees, defaults Mitsuba 3's (docs/scene-format.md, "Lights").
SpotCone readSpotCone(const JsonReader &l, const Point3f &position) {
    SpotCone cone;
    const auto direction = l.find("direction"), target = l.find("target");
    if (direction.has_value() == target.has_value())
        l.fail(direction ? "give \"direction\" or \"target\", not both" : "a spot light needs \"direction\" or \"target\"");
    const Vector3d axis = direction ? direction->vec3().cast<double>() : Vector3d((target->vec3() - position).cast<double>());
    if (!(axis.norm() > 0.0)) (direction ? *direction : *target).fail(direction ? "must be a non-zero vector" : "must differ from position");
    cone.direction = (axis / axis.norm()).cast<float>();
    auto str = [](float v) { std::ostringstream o; o << v; return o.str(); };
    const float cutoff = l.number("cutoff_angle", 20.0f);
    if (!(cutoff > 0.0f && cutoff <= 180.0f)) l.at("cutoff_angle").fail("must be in (0, 180] degrees (got " + str(cutoff) + ")");
    const float beam = l.number("beam_width", 0.75f * cutoff);
    if (!(beam >= 0.0f && beam <= cutoff)) l.at("beam_width").fail("must be in [0, cutoff_angle] = [0, " + str(cutoff) + "] degrees (got " + str(beam) + ")");
    cone.cutoffAngle = degToRad(cutoff);
    cone.beamWidth = degToRad(beam);
    return cone;
}

PointLight readLight(const JsonReader &l) {
    const std::string type = l.at("type").string();
    if (type == "point") l.expectObject({"type", "position", "intensity", "keys"});
    else if (type == "spot") l.expectObject({"type", "position", "intensity", "keys", "direction", "target", "beam_width", "cutoff_angle"});
    else l.at("type").fail("unknown light type '" + type + "' (known: point, spot)");
    PointLight light;
    light.position = l.at("position").vec3();
    light.intensity = l.at("intensity").color();
    if (type == "spot") light.spot = readSpotCone(l, light.position);
    if (auto k = l.find("keys")) light.track = readTransformKeys(*k);
    return light;
}

std::string stemOf(const std::string &path) {
    std::string base = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
    const size_t dot = base.find_last_of('.');
    return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

} // namespace

std::string MaterialFactory::knownTypes() const {
    std::string s;
    for (const auto &kv : readers) s += (s.empty() ? "" : ", ") + kv.first;
    return s;
}

Scene parseScene(const std::string &jsonText, const std::string &path, const MaterialFactory &materials, const SceneOptions &options) {
    const nlohmann::json j = parseJsonText(jsonText, path);
    const JsonReader root(j, path);
    root.expectObject({"frames", "camera", "materials", "objects", "lights", "render"});
    Scene scene;
    scene.path = path;
    scene.name = stemOf(path);
    scene.contentHash = hashString(jsonText);
    if (auto f = root.find("frames")) {
        scene.frames = f->integer();
        if (scene.frames < 1) f->fail("frames must be >= 1 (got " + std::to_string(scene.frames) + ")");
    }
    readCamera(root.at("camera"), scene);

    if (!options.camera.empty())
        throw InputError(path + ": a camera is chosen by name (" + options.camera + ") only in a glTF scene; this JSON scene has its own");
    Context ctx{scene, materials, {}, directoryOf(path), &scene.warnings, options};
    if (auto mats = root.find("materials")) {
        if (!mats->json().is_object()) mats->fail(std::string("expected an object of named materials, got ") + mats->json().type_name());
        for (auto it = mats->json().begin(); it != mats->json().end(); ++it) {
            const JsonReader m = mats->at(it.key());
            const std::string type = m.at("type").string();
            auto reader = materials.readers.find(type);
            if (reader == materials.readers.end()) m.at("type").fail("unknown material type '" + type + "' (known: " + materials.knownTypes() + ")");
            Material mat = reader->second(m, ctx.textures);
            if (auto c = m.find("cutout")) mat.cutout = readCutout(*c, ctx.textures);
            if (auto n = m.find("normal_map")) mat.normalMap = readNormalMap(*n, ctx.textures);
            mat.name = it.key();
            mat.type = type;
            ctx.materialIndex[mat.name] = int(scene.materials.size());
            scene.materials.push_back(std::move(mat));
        }
    }
    const JsonReader objects = root.at("objects");
    std::map<std::string, size_t> seen;
    for (size_t i = 0; i < objects.size(); ++i) {
        if (objects[i].has("gltf")) {
            readGltfObject(objects[i], ctx, seen);
            continue;
        }
        scene.objects.push_back(readObject(objects[i], ctx));
        if (!seen.emplace(scene.objects.back().name, i).second) objects[i].at("name").fail("duplicate object name '" + scene.objects.back().name + "'");
    }
    if (auto lights = root.find("lights"))
        for (size_t i = 0; i < lights->size(); ++i) scene.lights.push_back(readLight((*lights)[i]));
    if (auto r = root.find("render")) {
        if (!r->json().is_object()) r->fail(std::string("expected an object, got ") + r->json().type_name());
        scene.renderDefaults = r->json();
    }
    scene.contentHash = ctx.textures.foldFilesHash(scene.contentHash);
    return scene;
}

Scene loadScene(const std::string &path, const MaterialFactory &materials, const SceneOptions &options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(path + ": cannot read scene file");
    if (isGltfPath(path)) return gltfScene(text.str(), path, materials, options);
    return parseScene(text.str(), path, materials, options);
}

} // namespace trc
