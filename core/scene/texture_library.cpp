#include "core/scene/texture_library.h"

#include "core/util/content_hash.h"
#include "core/util/json_reader.h"

#include <cctype>
#include <cmath>

namespace trc {

const EnumNames<TextureWrap> &textureWrapNames() {
    static const EnumNames<TextureWrap> names("texture wrap mode",
                                              {{TextureWrap::Repeat, "repeat"}, {TextureWrap::ClampToEdge, "clamp"}, {TextureWrap::MirroredRepeat, "mirror"}});
    return names;
}

const EnumNames<TextureFilter> &textureFilterNames() {
    static const EnumNames<TextureFilter> names("texture filter", {{TextureFilter::Bilinear, "bilinear"}, {TextureFilter::Nearest, "nearest"}});
    return names;
}

const EnumNames<TextureEncoding> &textureEncodingNames() {
    static const EnumNames<TextureEncoding> names("texture encoding", {{TextureEncoding::Srgb, "srgb"}, {TextureEncoding::Linear, "linear"}});
    return names;
}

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

/// A texture entry's "uv_transform": [[a, b, tx], [c, d, ty]], uv' = (a u + b v + tx, c u + d v + ty), its 2x2 part invertible.
UvTransform readUvTransform(const JsonReader &t) {
    if (!t.json().is_array() || t.size() != 2) t.fail("expected two rows [[a, b, tx], [c, d, ty]]");
    UvTransform x;
    for (size_t r = 0; r < 2; ++r) {
        const JsonReader row = t[r];
        if (!row.json().is_array() || row.size() != 3) row.fail("expected a row of three numbers");
        x.linear(Eigen::Index(r), 0) = row[0].number();
        x.linear(Eigen::Index(r), 1) = row[1].number();
        x.offset[Eigen::Index(r)] = row[2].number();
    }
    const float det = x.linear.determinant();
    if (!(std::abs(det) > 0.0f) || !std::isfinite(det)) t.fail("the 2x2 part [[a, b], [c, d]] must be invertible and finite");
    return x;
}

} // namespace

void writeSamplerJson(const TextureSampler &s, nlohmann::json &entry) {
    entry["wrap"] = {textureWrapNames().name(s.wrapS), textureWrapNames().name(s.wrapT)};
    entry["filter"] = textureFilterNames().name(s.filter);
    if (const auto &t = s.transform) entry["uv_transform"] = {{t->linear(0, 0), t->linear(0, 1), t->offset.x()}, {t->linear(1, 0), t->linear(1, 1), t->offset.y()}};
}

TextureEntry readTextureEntry(const JsonReader &v, bool colour, TextureLibrary &textures) {
    TextureEntry e;
    if (auto scale = v.find("scale")) e.scale = colour && scale->json().is_array() ? scale->color() : Color3f::Constant(scale->positive());
    const TextureEncoding encoding = readSetting(v, "encoding", textureEncodingNames(), colour ? TextureEncoding::Srgb : TextureEncoding::Linear);
    if (auto wrap = v.find("wrap"); wrap && wrap->json().is_array()) { // [s, t]
        if (wrap->size() != 2) wrap->fail("expected one wrap mode or two, [s, t]");
        e.sampler.wrapS = textureWrapNames().parse((*wrap)[0].string(), wrap->file() + ": " + wrap->path());
        e.sampler.wrapT = textureWrapNames().parse((*wrap)[1].string(), wrap->file() + ": " + wrap->path());
    } else {
        e.sampler.wrapS = e.sampler.wrapT = readSetting(v, "wrap", textureWrapNames(), TextureWrap::Repeat);
    }
    e.sampler.filter = readSetting(v, "filter", textureFilterNames(), TextureFilter::Bilinear);
    if (auto t = v.find("uv_transform")) e.sampler.transform = readUvTransform(*t);
    const JsonReader name = v.at("texture");
    const std::string n = name.string();
    if (auto enc = v.find("encoding"); enc && encoding == TextureEncoding::Srgb && isExrName(n))
        enc->fail("an OpenEXR texture holds linear values: \"srgb\" does not apply (give \"linear\" or leave \"encoding\" out)");
    try {
        e.texture = textures.get(n.empty() || n[0] == '/' || n[0] == '#' ? n : directoryOf(name.file()) + n, encoding);
    } catch (const InputError &err) {
        name.fail(err.what());
    }
    return e;
}

void TextureLibrary::add(const std::string &key, std::shared_ptr<const Texture> texture) { keyed_[key] = std::move(texture); }

std::shared_ptr<const Texture> TextureLibrary::get(const std::string &name, TextureEncoding encoding) {
    if (auto it = keyed_.find(name); it != keyed_.end()) return it->second;
    const std::string &path = name;
    auto [it, inserted] = files_.try_emplace({path, encoding});
    if (inserted) {
        try {
            it->second = std::make_shared<const Texture>(loadTexture(path, encoding));
        } catch (...) {
            files_.erase(it);
            throw;
        }
        readOrder_.push_back(path);
    }
    return it->second;
}

uint64_t TextureLibrary::foldFilesHash(uint64_t h) const {
    for (const std::string &path : readOrder_)
        if (!hashFile(path, h)) h = hashString(path, h);
    return h;
}

} // namespace trc
