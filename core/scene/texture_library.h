// The textures a scene's materials use, each decoded once (docs/algorithms.md §7.8), and the names of the
// texture settings a scene file may give (docs/scene-format.md, "Textures").
#pragma once

#include "core/image/texture.h"
#include "core/util/enum_names.h"

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace trc {

const EnumNames<TextureWrap> &textureWrapNames();
const EnumNames<TextureFilter> &textureFilterNames();
const EnumNames<TextureEncoding> &textureEncodingNames();

class JsonReader;
class TextureLibrary;

/// A texture entry of a scene file (docs/scene-format.md, "Textures").
struct TextureEntry {
    std::shared_ptr<const Texture> texture;
    TextureSampler sampler;
    Color3f scale = Color3f::Ones();
};

/// A sampler as the "wrap" ([s, t]), "filter" and, where it has a transform, "uv_transform" ([[a, b, tx], [c, d, ty]])
/// keys of a texture entry (docs/scene-format.md, "Textures"), written into `entry`.
void writeSamplerJson(const TextureSampler &s, nlohmann::json &entry);

/// Reads the texture entry `v`: {"texture": file or key, "scale": number (or [r, g, b] when `colour`), "encoding"
/// (default srgb for a colour, linear else), "wrap": mode or [s, t], "filter", "uv_transform"}; the caller checks which keys `v` may
/// hold. A relative file is read from the folder of v's file. InputError naming the file and the key.
TextureEntry readTextureEntry(const JsonReader &v, bool colour, TextureLibrary &textures);

/// A material names a texture by a key a loader registered (a glTF image, baked into a material's parameters)
/// or by an image file's path (PNG, JPEG or OpenEXR; the caller resolves relative paths).
class TextureLibrary {
public:
    /// Registers `texture` under `key` (a loader's own name; keys start with '#', which no file path given here does).
    void add(const std::string &key, std::shared_ptr<const Texture> texture);
    /// The texture `name` refers to: a registered key, else the file, read with `encoding` the first time
    /// (the same file with the other encoding is another texture). InputError naming the file when it cannot be read.
    std::shared_ptr<const Texture> get(const std::string &name, TextureEncoding encoding);
    /// The content hash of every file read, folded into `h` in the order read (core/util/content_hash.h).
    uint64_t foldFilesHash(uint64_t h) const;

private:
    std::map<std::string, std::shared_ptr<const Texture>> keyed_;
    std::map<std::pair<std::string, TextureEncoding>, std::shared_ptr<const Texture>> files_;
    std::vector<std::string> readOrder_;
};

} // namespace trc
