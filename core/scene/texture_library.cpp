#include "core/scene/texture_library.h"

#include "core/util/content_hash.h"
#include "core/util/json_reader.h"

#include <cctype>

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

} // namespace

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
