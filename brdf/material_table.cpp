#include "brdf/material_table.h"

#include "brdf/diffuse.h"
#include "brdf/ggx.h"
#include "brdf/phong.h"
#include "brdf/textured_material.h"
#include "core/util/json_reader.h"

#include <cctype>

namespace trc {

namespace {

/// A colour (or, with !colour, a scalar > 0) parameter: a number or [r, g, b], or a texture entry
/// {"texture": file or key, "scale", "encoding", "wrap", "filter"} (docs/scene-format.md, "Textures").
SurfaceParameter readParameter(const JsonReader &m, const char *key, const Color3f &def, bool colour, TextureLibrary &textures) {
    SurfaceParameter p;
    p.factor = def;
    const std::optional<JsonReader> v = m.find(key);
    if (!v) return p;
    if (!v->json().is_object()) {
        p.factor = colour ? v->color() : Color3f::Constant(v->positive());
        return p;
    }
    v->expectObject({"texture", "scale", "encoding", "wrap", "filter", "uv_transform"});
    const TextureEntry t = readTextureEntry(*v, colour, textures);
    p.factor = t.scale;
    p.texture = t.texture;
    p.sampler = t.sampler;
    return p;
}

/// A material of `model` from its parameters: the plain BSDF when none is textured (the pixels of an untextured
/// scene are as before), else a TexturedMaterial with its planning BSDF (docs/algorithms.md §7.8).
Material makeMaterial(const TexturedLobes &lobes) {
    Material out;
    if (!lobes.diffuse.texture && !lobes.specular.texture && !lobes.lobe.texture) {
        out.bsdf = makeBsdf(lobes.model, lobes.diffuse.factor, lobes.specular.factor, lobes.lobe.factor[0]);
        return out;
    }
    auto material = std::make_shared<const TexturedMaterial>(lobes);
    out.bsdf = material->planningBsdf();
    out.textured = material;
    return out;
}

Material readDiffuse(const JsonReader &m, TextureLibrary &textures) {
    m.expectObject({"type", "albedo", "cutout", "normal_map"}); // read by the scene loader
    TexturedLobes lobes;
    lobes.model = LobeModel::Diffuse;
    lobes.diffuse = readParameter(m, "albedo", Color3f::Constant(0.5f), true, textures);
    return makeMaterial(lobes);
}

/// A diffuse + specular material of `model` whose lobe parameter is `lobeKey` (docs/scene-format.md gives the defaults).
Material readTwoLobes(const JsonReader &m, LobeModel model, const char *lobeKey, const Color3f &diffuse, const Color3f &specular, float lobe,
                      TextureLibrary &textures) {
    m.expectObject({"type", "diffuse", "specular", lobeKey, "cutout", "normal_map"}); // the last two read by the scene loader
    TexturedLobes lobes;
    lobes.model = model;
    lobes.diffuse = readParameter(m, "diffuse", diffuse, true, textures);
    lobes.specular = readParameter(m, "specular", specular, true, textures);
    lobes.lobe = readParameter(m, lobeKey, Color3f::Constant(lobe), false, textures);
    return makeMaterial(lobes);
}

Material readPhong(const JsonReader &m, TextureLibrary &textures) {
    return readTwoLobes(m, LobeModel::Phong, "exponent", Color3f::Constant(0.5f), Color3f::Constant(0.2f), 30.0f, textures);
}

Material readGGX(const JsonReader &m, TextureLibrary &textures) { return readTwoLobes(m, LobeModel::GGX, "alpha", Color3f::Zero(), Color3f::Ones(), 0.1f, textures); }

Material readEmitter(const JsonReader &m, TextureLibrary &textures) {
    m.expectObject({"type", "radiance", "cutout", "normal_map"}); // read by the scene loader
    m.at("radiance"); // required
    const SurfaceParameter p = readParameter(m, "radiance", Color3f::Zero(), true, textures);
    Material out;
    out.radiance = p.factor;
    out.emission = p.texture;
    out.emissionSampler = p.sampler;
    return out;
}

/// An MTL map (map_Kd, map_Ks) as a texture scaling `factor` (MTL multiplies Kd by map_Kd); none when `path` is empty.
SurfaceParameter mtlParameter(const Color3f &factor, const std::string &path, const std::string &file, TextureLibrary &textures) {
    SurfaceParameter p;
    p.factor = factor;
    if (path.empty()) return p;
    try {
        p.texture = textures.get(path, TextureEncoding::Srgb);
    } catch (const InputError &e) {
        throw InputError(file + ": material uses a texture that cannot be read: " + e.what());
    }
    return p;
}

Material fromMtl(const MtlParameters &m, TextureLibrary &textures) {
    Material out;
    if ((m.ke > 0.0f).any()) {
        out.type = "emitter";
        out.radiance = m.ke;
    } else {
        TexturedLobes lobes;
        const bool glossy = (m.ks > 0.0f).any();
        lobes.model = glossy ? LobeModel::Phong : LobeModel::Diffuse;
        lobes.diffuse = mtlParameter(m.kd, m.mapKd, m.file, textures);
        lobes.specular = mtlParameter(m.ks, glossy ? m.mapKs : std::string(), m.file, textures);
        lobes.lobe.factor = Color3f::Constant(m.shininess > 0.0f ? m.shininess : 1.0f);
        out = makeMaterial(lobes);
        out.type = glossy ? "phong" : "diffuse";
    }
    out.name = m.name;
    return out;
}

} // namespace

const MaterialFactory &materialTable() {
    static const MaterialFactory table{{{"diffuse", readDiffuse}, {"phong", readPhong}, {"ggx", readGGX}, {"emitter", readEmitter}}, fromMtl};
    return table;
}

} // namespace trc
