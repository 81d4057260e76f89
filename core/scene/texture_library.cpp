#include "core/scene/texture_library.h"

#include "core/util/content_hash.h"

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
