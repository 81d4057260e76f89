// `trc export SCENE --frame F --out DIR`: one frame of a scene (JSON or glTF) as a
// static trc JSON scene: DIR/scene.json and DIR/meshes/NAME.obj, every object in world
// space at frame F, the camera and point and spot lights at F, frames 1, the render block.
// tools/validate_reference.py hands the result to tools/mitsuba_scene.py, which reads
// trc JSON scenes only. Materials are written back from their BSDFs' parameters
// (brdf/: Diffuse::albedo, DiffuseSpecularBsdf's diffuse and specular, GGX::alpha,
// Phong::exponent), so MTL and glTF materials come out as trc's own types. A textured material's
// parameters (brdf/textured_material.h) become texture entries naming linear float OpenEXR files written
// beside the scene, DIR/textures/NAME.exr, with the factor as "scale" and the sampler's wrap and filter;
// meshes with texture coordinates get `vt` lines, through the texture transform their material's textures share
// (glTF's KHR_texture_transform) where they share one, else the entries keep their "uv_transform".
#include "apps/cli/commands.h"
#include "apps/cli/options.h"
#include "apps/render/render_options.h"
#include "apps/render/render_settings.h"

#include "brdf/diffuse.h"
#include "brdf/ggx.h"
#include "brdf/material_table.h"
#include "brdf/phong.h"
#include "brdf/textured_material.h"

#include "core/image/image.h"
#include "core/scene/texture_library.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

namespace trc {

namespace {

const CommandSpec &exportSpec() {
    static const CommandSpec spec = [] {
        CommandSpec s{"export",
                      "SCENE --out DIR [--frame F] [--fps F] [--camera NAME] [--default-camera] [--default-light]",
                      "Writes frame F of a scene (trc JSON or glTF) as a one-frame trc JSON scene:\n"
                      "DIR/scene.json and one OBJ per object and material, DIR/meshes/NAME.obj, in world\n"
                      "space at frame F (spheres stay spheres, with their world centre and radius, or with\n"
                      "their placement as a key where their material is textured); the materials by their\n"
                      "trc parameters (textures as linear float EXR files, DIR/textures/NAME.exr), the\n"
                      "camera and point and spot lights at F, the render\n"
                      "block. `trc render DIR/scene.json --mode pt` renders the pixels of the scene's\n"
                      "frame F (up to float rounding: the geometry is placed before the BVH is built).",
                      {{"out", "DIR", "", "output directory (required)"}, {"frame", "F", "0", "the frame to export"}},
                      1};
        for (const char *name : kSceneLoadOptions) s.options.push_back(optionSpec(renderOption(name)));
        return s;
    }();
    return spec;
}

nlohmann::json vec(const Vector3f &v) { return {v.x(), v.y(), v.z()}; }

/// A file-name-safe stem: letters, digits, '-', '_' and '.'; anything else becomes '_'.
std::string safeStem(const std::string &name) {
    std::string s;
    for (char c : name) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
    return s.empty() || s[0] == '.' ? "_" + s : s;
}

/// `base`, or base#2, base#3 ... : the first not in `used` (which it joins).
std::string unique(const std::string &base, std::set<std::string> &used, const std::string &sep) {
    std::string name = base;
    for (int k = 2; !used.insert(name).second; ++k) name = base + sep + std::to_string(k);
    return name;
}

/// The texture files an export writes: each texture once, under the name of its first use.
struct TextureFiles {
    struct File {
        std::string path; ///< relative to the export's folder
        const Texture *texture;
    };
    std::vector<File> files;
    std::map<const Texture *, std::string> pathOf;
    std::set<std::string> usedStems;

    const std::string &add(const Texture *t, const std::string &stem) {
        auto it = pathOf.find(t);
        if (it != pathOf.end()) return it->second;
        files.push_back({"textures/" + unique(safeStem(stem), usedStems, "_") + ".exr", t});
        return pathOf[t] = files.back().path;
    }
};

/// One parameter of a textured material as trc JSON: its factor (a colour, or the red channel of a scalar), or a
/// texture entry naming the EXR file of its texels with the factor as "scale" (brdf/material_table.cpp readParameter).
nlohmann::json parameterJson(const SurfaceParameter &p, bool colour, const std::string &stem, TextureFiles &files) {
    const nlohmann::json factor = colour ? vec(p.factor) : nlohmann::json(p.factor[0]);
    if (!p.texture) return factor;
    nlohmann::json j = {{"texture", files.add(p.texture.get(), stem)}, {"scale", factor}, {"encoding", textureEncodingNames().name(TextureEncoding::Linear)}};
    writeSamplerJson(p.sampler, j);
    return j;
}

/// A textured material (brdf/textured_material.h) as a trc JSON "materials" entry of its model's type.
nlohmann::json texturedJson(const TexturedLobes &l, const std::string &name, TextureFiles &files) {
    auto param = [&](const SurfaceParameter &p, const char *key, bool colour) { return parameterJson(p, colour, name + "-" + key, files); };
    switch (l.model) {
    case LobeModel::Diffuse: break;
    case LobeModel::Phong:
        return {{"type", "phong"}, {"diffuse", param(l.diffuse, "diffuse", true)}, {"specular", param(l.specular, "specular", true)},
                {"exponent", param(l.lobe, "exponent", false)}};
    case LobeModel::GGX:
        return {{"type", "ggx"}, {"diffuse", param(l.diffuse, "diffuse", true)}, {"specular", param(l.specular, "specular", true)},
                {"alpha", param(l.lobe, "alpha", false)}};
    }
    return {{"type", "diffuse"}, {"albedo", param(l.diffuse, "albedo", true)}};
}

/// A texture entry naming the EXR file of `t` (linear) with the sampler's wrap, filter and transform, plus `extra`'s keys.
nlohmann::json textureEntryJson(const Texture &t, const TextureSampler &s, const std::string &stem, TextureFiles &files, nlohmann::json extra) {
    extra["texture"] = files.add(&t, stem);
    writeSamplerJson(s, extra);
    return extra;
}

/// A material's cut-out and normal map as its "cutout" and "normal_map" keys (docs/scene-format.md), written into `j`.
void surfaceJson(const Material &m, const std::string &name, TextureFiles &files, nlohmann::json &j) {
    if (const auto &c = m.cutout) {
        if (c->texture)
            j["cutout"] = textureEntryJson(*c->texture, c->sampler, name + "-coverage", files, {{"scale", c->factor}, {"cutoff", c->cutoff}});
        else
            j["cutout"] = c->factor >= c->cutoff ? 1.0f : 0.0f; // a constant coverage against the default cutoff 0.5
    }
    if (const auto &n = m.normalMap) j["normal_map"] = textureEntryJson(*n->texture, n->sampler, name + "-normal", files, {{"scale", n->scale}});
}

/// A material's type and BSDF (or emission) parameters as a trc JSON "materials" entry.
nlohmann::json materialBsdfJson(const Material &m, const std::string &name, TextureFiles &files) {
    if (m.isEmitter()) {
        SurfaceParameter radiance;
        radiance.factor = m.radiance;
        radiance.texture = m.emission;
        radiance.sampler = m.emissionSampler;
        return {{"type", "emitter"}, {"radiance", parameterJson(radiance, true, name + "-radiance", files)}};
    }
    if (m.textured) {
        if (auto *t = dynamic_cast<const TexturedMaterial *>(m.textured.get())) return texturedJson(t->lobes(), name, files);
        throw InputError("trc export: material '" + m.name + "' (type " + m.type + ") has textures with no trc JSON form to export");
    }
    if (auto *d = dynamic_cast<const Diffuse *>(m.bsdf.get())) return {{"type", "diffuse"}, {"albedo", vec(d->albedo())}};
    if (auto *g = dynamic_cast<const GGX *>(m.bsdf.get()))
        return {{"type", "ggx"}, {"diffuse", vec(g->diffuseReflectance())}, {"specular", vec(g->specularReflectance())}, {"alpha", g->alpha()}};
    if (auto *p = dynamic_cast<const Phong *>(m.bsdf.get()))
        return {{"type", "phong"}, {"diffuse", vec(p->diffuseReflectance())}, {"specular", vec(p->specularReflectance())}, {"exponent", p->exponent()}};
    throw InputError("trc export: material '" + m.name + "' (type " + m.type + ") has no trc JSON form to export");
}

/// The samplers of every texture a material reads.
std::vector<TextureSampler> materialSamplers(const Material &m) {
    std::vector<TextureSampler> out;
    if (m.emission) out.push_back(m.emissionSampler);
    if (auto *t = dynamic_cast<const TexturedMaterial *>(m.textured.get()))
        for (const SurfaceParameter *p : {&t->lobes().diffuse, &t->lobes().specular, &t->lobes().lobe})
            if (p->texture) out.push_back(p->sampler);
    if (m.cutout && m.cutout->texture) out.push_back(m.cutout->sampler);
    if (m.normalMap) out.push_back(m.normalMap->sampler);
    return out;
}

/// The texture coordinate transform every texture of `m` shares (KHR_texture_transform, docs/algorithms.md §7.8), or
/// none where they have none or differ: a shared one is written into the meshes' `vt` instead of the texture entries,
/// so that tools/mitsuba_scene.py (whose bitmaps have no such key) reads the scene.
std::optional<UvTransform> sharedUvTransform(const Material &m) {
    const std::vector<TextureSampler> samplers = materialSamplers(m);
    if (samplers.empty() || !samplers.front().transform) return std::nullopt;
    for (const TextureSampler &s : samplers)
        if (s.transform != samplers.front().transform) return std::nullopt;
    return samplers.front().transform;
}

/// A material as a trc JSON "materials" entry, from what its BSDF holds (its textures join `files`); with
/// uvBaked its texture entries leave out their (shared) transform, which the meshes' texture coordinates carry.
nlohmann::json materialJson(const Material &m, const std::string &name, TextureFiles &files, bool uvBaked) {
    nlohmann::json j = materialBsdfJson(m, name, files);
    surfaceJson(m, name, files, j);
    if (uvBaked)
        for (auto &entry : j)
            if (entry.is_object()) entry.erase("uv_transform");
    return j;
}

void appendf(std::string &out, const char *fmt, float a, float b, float c, const char *tag) {
    char buf[128];
    const int n = std::snprintf(buf, sizeof buf, fmt, tag, double(a), double(b), double(c));
    out.append(buf, size_t(n));
}

/// The triangles of `mesh` whose material is `material`, placed by `world`, as OBJ text
/// (positions with 9 significant digits, which round-trip a float; normals when the mesh has them; texture coordinates
/// mapped by uvMap where given).
std::string objText(const TriangleMesh &mesh, int material, const Similarity &world, const std::optional<UvTransform> &uvMap, const std::string &comment) {
    std::vector<int> remap(mesh.positions.size(), -1);
    std::vector<int> used;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        if (mesh.triangleMaterial[t] != material) continue;
        for (int k = 0; k < 3; ++k) {
            const int v = mesh.triangles[t][k];
            if (remap[size_t(v)] < 0) {
                remap[size_t(v)] = int(used.size()) + 1;
                used.push_back(v);
            }
        }
    }
    const bool normals = !mesh.normals.empty(), uvs = !mesh.uvs.empty();
    std::string out = "# " + comment + "\n";
    out.reserve(used.size() * (40 + (normals ? 40 : 0) + (uvs ? 30 : 0)) + mesh.triangles.size() * 40);
    for (int v : used) {
        const Point3f p = world.point(mesh.positions[size_t(v)]);
        appendf(out, "%s %.9g %.9g %.9g\n", p.x(), p.y(), p.z(), "v");
    }
    if (normals)
        for (int v : used) {
            // Unnormalized like the interpolation trc does before it normalizes: rotation only (uniform scale).
            const Vector3f n = world.rotation * mesh.normals[size_t(v)];
            appendf(out, "%s %.9g %.9g %.9g\n", n.x(), n.y(), n.z(), "vn");
        }
    if (uvs)
        for (int v : used) {
            // OBJ's v grows upward, trc's downward (docs/algorithms.md §7.8): the OBJ loader reads 1 - v back.
            const Point2f uv = uvMap ? uvMap->apply(mesh.uvs[size_t(v)]) : mesh.uvs[size_t(v)];
            char buf[64];
            const int n = std::snprintf(buf, sizeof buf, "vt %.9g %.9g\n", double(uv.x()), double(1.0f - uv.y()));
            out.append(buf, size_t(n));
        }
    // Every vertex has its position, texture coordinate and normal at the same index: v, v/vt, v//vn or v/vt/vn.
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        if (mesh.triangleMaterial[t] != material) continue;
        out += 'f';
        for (int k = 0; k < 3; ++k) {
            const std::string a = std::to_string(remap[size_t(mesh.triangles[t][k])]);
            out += ' ' + a + (uvs ? "/" + a : normals ? "/" : "") + (normals ? "/" + a : "");
        }
        out += '\n';
    }
    return out;
}

} // namespace

int exportCommand(const std::vector<std::string> &argv) {
    const ParsedArgs args = parseArgs(exportSpec(), argv);
    if (printHelpIfAsked(exportSpec(), args)) return 0;
    const auto outArg = args.get("out");
    if (!outArg || outArg->empty()) throw InputError("trc export: --out DIR is required");
    const Scene scene = loadScene(args.positionals[0], sceneOptions(args));
    printSceneMessages(scene);
    const int frame = args.has("frame") ? parseInt(*args.get("frame"), "trc export: --frame", 0, scene.frames - 1) : 0;
    const float t = float(frame);

    // Everything is decided before anything is written: bad input leaves no file.
    nlohmann::json materials = nlohmann::json::object();
    std::vector<std::string> materialName(scene.materials.size());
    std::set<std::string> usedMaterials;
    TextureFiles textureFiles;
    // A material's shared texture transform goes into its meshes' vt, unless a sphere (whose uv trc computes) uses it.
    std::vector<std::optional<UvTransform>> uvMap(scene.materials.size());
    for (size_t i = 0; i < scene.materials.size(); ++i) uvMap[i] = sharedUvTransform(scene.materials[i]);
    for (const Object &o : scene.objects)
        if (o.isSphere) uvMap[size_t(o.material)].reset();
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        materialName[i] = unique(scene.materials[i].name, usedMaterials, "#");
        materials[materialName[i]] = materialJson(scene.materials[i], materialName[i], textureFiles, uvMap[i].has_value());
    }
    struct MeshFile {
        std::string path, text;
    };
    std::vector<MeshFile> meshFiles;
    std::set<std::string> usedStems, usedNames;
    nlohmann::json objects = nlohmann::json::array();
    for (const Object &o : scene.objects) {
        const Similarity world = o.track.eval(t);
        if (o.isSphere) {
            nlohmann::json sphere = {{"name", unique(o.name, usedNames, "#")}, {"material", materialName[size_t(o.material)]}};
            if (!scene.materials[size_t(o.material)].textured) {
                sphere["sphere"] = {{"center", vec(world.point(o.sphere.center))}, {"radius", o.sphere.radius * world.scale}};
            } else {
                // A sphere's texture coordinates follow its model-space normal (core/render/accel.cpp, docs/algorithms.md §7.8):
                // a textured one keeps its model centre and radius and its rotation, as one key.
                sphere["sphere"] = {{"center", vec(o.sphere.center)}, {"radius", o.sphere.radius}};
                nlohmann::json key = {{"frame", 0}, {"translate", vec(world.translate)}, {"scale", world.scale}};
                const Eigen::AngleAxisf r(world.rotation);
                if (r.angle() != 0.0f) key["rotate"] = {r.axis().x(), r.axis().y(), r.axis().z(), double(r.angle()) * 180.0 / double(kPi)};
                sphere["keys"] = nlohmann::json::array({key});
            }
            objects.push_back(sphere);
            continue;
        }
        // One object per material: trc JSON objects (and tools/mitsuba_scene.py) take one material each.
        std::vector<int> mats;
        for (int m : o.mesh.triangleMaterial)
            if (std::find(mats.begin(), mats.end(), m) == mats.end()) mats.push_back(m);
        for (int m : mats) {
            const std::string name = unique(mats.size() == 1 ? o.name : o.name + "/" + scene.materials[size_t(m)].name, usedNames, "#");
            const std::string stem = unique(safeStem(name), usedStems, "_");
            meshFiles.push_back({"meshes/" + stem + ".obj", objText(o.mesh, m, world, uvMap[size_t(m)], "trc export: " + scene.path + " frame " + std::to_string(frame) + ", object " + name)});
            objects.push_back({{"name", name}, {"mesh", meshFiles.back().path}, {"material", materialName[size_t(m)]}});
        }
    }
    nlohmann::json lights = nlohmann::json::array();
    for (const PointLight &l : scene.lights) lights.push_back(lightToJson(l, l.track.eval(t)));
    const CameraKey cam = scene.camera.eval(t);
    nlohmann::json render = scene.renderDefaults;
    render.erase("frames"); // the scene has one frame now
    const nlohmann::json out = {{"frames", 1},
                                {"camera",
                                 {{"resolution", {scene.width, scene.height}},
                                  {"fov", scene.fov},
                                  {"keys", {{{"frame", 0}, {"eye", vec(cam.eye)}, {"target", vec(cam.target)}, {"up", vec(cam.up)}}}}}},
                                {"materials", materials},
                                {"objects", objects},
                                {"lights", lights},
                                {"render", render}};

    const std::filesystem::path dir(*outArg);
    std::error_code ec;
    for (const std::string sub : {"meshes", textureFiles.files.empty() ? "" : "textures"}) {
        std::filesystem::create_directories(dir / sub, ec);
        if (ec) throw InputError("trc export: --out: cannot create " + (dir / sub).string() + ": " + ec.message());
    }
    for (const MeshFile &f : meshFiles) writeTextAtomically((dir / f.path).string(), f.text);
    for (const TextureFiles::File &f : textureFiles.files) {
        // R, G, B and A: a cut-out reads its coverage from the alpha channel.
        Image image(f.texture->width(), f.texture->height()), alpha(image.width, image.height);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                image.at(x, y) = f.texture->texel(x, y).head<3>();
                alpha.at(x, y) = Color3f::Constant(f.texture->texel(x, y)[3]);
            }
        writeExr({{kColorChannels, &image}, {{"A", "", ""}, &alpha}}, (dir / f.path).string());
    }
    writeTextAtomically((dir / "scene.json").string(), out.dump(2) + "\n"); // last: a scene.json names only written meshes
    std::cout << "trc export: " << scene.path << " frame " << frame << " -> " << (dir / "scene.json").string() << " (" << objects.size() << " objects, "
              << meshFiles.size() << " OBJ files, " << textureFiles.files.size() << " textures, " << lights.size() << " point and spot lights)\n";
    return 0;
}

} // namespace trc
