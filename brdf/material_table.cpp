#include "brdf/material_table.h"

#include "brdf/diffuse.h"
#include "brdf/ggx.h"
#include "brdf/phong.h"
#include "brdf/textured_material.h"
#include "core/util/json_reader.h"

#include <cctype>

namespace trc {

namespace {

std::string directoryOf(const std::string &file) {
    const size_t slash = file.find_last_of('/');
    return slash == std::string::npos ? std::string() : file.substr(0, slash + 1);
}

/// Whether a texture file's name ends in ".exr" (any case): OpenEXR, whose values are linear (core/image/texture.h loadTexture).
bool isExrName(const std::string &n) {
    if (n.size() < 4) return false;
    std::string ext = n.substr(n.size() - 4);
    for (char &c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".exr";
}

/// The enumerated setting `key` of a texture entry, `def` when absent.
template <class E> E readSetting(const JsonReader &t, const char *key, const EnumNames<E> &names, E def) {
    auto v = t.find(key);
    return v ? names.parse(v->string(), v->file() + ": " + v->path()) : def;
}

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
    v->expectObject({"texture", "scale", "encoding", "wrap", "filter"});
    p.factor = Color3f::Ones();
    if (auto scale = v->find("scale")) p.factor = colour && scale->json().is_array() ? scale->color() : Color3f::Constant(scale->positive());
    const TextureEncoding encoding = readSetting(*v, "encoding", textureEncodingNames(), colour ? TextureEncoding::Srgb : TextureEncoding::Linear);
    if (auto wrap = v->find("wrap"); wrap && wrap->json().is_array()) { // [s, t]
        wrap->expectArray(2);
        if (wrap->size() != 2) wrap->fail("expected one wrap mode or two, [s, t]");
        p.sampler.wrapS = textureWrapNames().parse((*wrap)[0].string(), wrap->file() + ": " + wrap->path());
        p.sampler.wrapT = textureWrapNames().parse((*wrap)[1].string(), wrap->file() + ": " + wrap->path());
    } else {
        p.sampler.wrapS = p.sampler.wrapT = readSetting(*v, "wrap", textureWrapNames(), TextureWrap::Repeat);
    }
    p.sampler.filter = readSetting(*v, "filter", textureFilterNames(), TextureFilter::Bilinear);
    const JsonReader name = v->at("texture");
    const std::string n = name.string();
    if (auto e = v->find("encoding"); e && encoding == TextureEncoding::Srgb && isExrName(n))
        e->fail("an OpenEXR texture holds linear values: \"srgb\" does not apply (give \"linear\" or leave \"encoding\" out)");
    try {
        p.texture = textures.get(n.empty() || n[0] == '/' || n[0] == '#' ? n : directoryOf(name.file()) + n, encoding);
    } catch (const InputError &e) {
        name.fail(e.what());
    }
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
    m.expectObject({"type", "albedo"});
    TexturedLobes lobes;
    lobes.model = LobeModel::Diffuse;
    lobes.diffuse = readParameter(m, "albedo", Color3f::Constant(0.5f), true, textures);
    return makeMaterial(lobes);
}

Material readPhong(const JsonReader &m, TextureLibrary &textures) {
    m.expectObject({"type", "diffuse", "specular", "exponent"});
    TexturedLobes lobes;
    lobes.model = LobeModel::Phong;
    lobes.diffuse = readParameter(m, "diffuse", Color3f::Constant(0.5f), true, textures);
    lobes.specular = readParameter(m, "specular", Color3f::Constant(0.2f), true, textures);
    lobes.lobe = readParameter(m, "exponent", Color3f::Constant(30.0f), false, textures);
    return makeMaterial(lobes);
}

Material readGGX(const JsonReader &m, TextureLibrary &textures) {
    m.expectObject({"type", "diffuse", "specular", "alpha"});
    TexturedLobes lobes;
    lobes.model = LobeModel::GGX;
    lobes.diffuse = readParameter(m, "diffuse", Color3f::Zero(), true, textures);
    lobes.specular = readParameter(m, "specular", Color3f::Ones(), true, textures);
    lobes.lobe = readParameter(m, "alpha", Color3f::Constant(0.1f), false, textures);
    return makeMaterial(lobes);
}

Material readEmitter(const JsonReader &m, TextureLibrary &) {
    m.expectObject({"type", "radiance"});
    Material out;
    out.radiance = m.at("radiance").color();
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
