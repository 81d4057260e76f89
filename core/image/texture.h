// Image textures: linear RGBA texels, filtered lookups with glTF's wrap modes, and PNG / JPEG decoding
// (docs/algorithms.md §7.7). What a texture means on a surface (base colour, roughness ...) is the caller's.
#pragma once

#include "core/util/math.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace trc {

/// How a texture coordinate outside [0, 1] maps into the image, per axis (glTF 10497, 33071, 33648).
enum class TextureWrap : uint8_t { Repeat, ClampToEdge, MirroredRepeat };
/// How a lookup combines texels: the four around the coordinate, or the one containing it.
enum class TextureFilter : uint8_t { Bilinear, Nearest };
/// How 8/16-bit colour channels decode: sRGB transfer or plain value / max; alpha is always linear.
enum class TextureEncoding : uint8_t { Srgb, Linear };

/// An affine map of texture coordinates, uv' = linear uv + offset, applied before a lookup (glTF's
/// KHR_texture_transform; docs/algorithms.md §7.8).
struct UvTransform {
    Eigen::Matrix2f linear = Eigen::Matrix2f::Identity();
    Vector2f offset = Vector2f::Zero();

    /// KHR_texture_transform's T(offset) R(rotation) S(scale), rotation in radians.
    static UvTransform fromOffsetRotationScale(const Vector2f &offset, float rotation, const Vector2f &scale);
    Point2f apply(const Point2f &uv) const { return linear * uv + offset; }
    /// The map back (linear must be invertible).
    UvTransform inverse() const;
    /// This map after `first`: uv -> apply(first.apply(uv)).
    UvTransform after(const UvTransform &first) const;
    bool operator==(const UvTransform &o) const { return linear == o.linear && offset == o.offset; }
    bool operator!=(const UvTransform &o) const { return !(*this == o); }
};

/// The wrap mode of each axis (S along u, T along v), the filter of a lookup and the map of its coordinates.
struct TextureSampler {
    TextureWrap wrapS = TextureWrap::Repeat, wrapT = TextureWrap::Repeat;
    TextureFilter filter = TextureFilter::Bilinear;
    std::optional<UvTransform> transform; ///< applied to uv before wrapping; none: uv as given
};

/// Linear RGBA.
using Texel = Eigen::Array4f;

/// The most texels a decoded texture may have (16384²); a larger image is refused as input.
constexpr int64_t kMaxTextureTexels = int64_t(16384) * 16384;

class Texture {
public:
    /// A 1x1 opaque white texture.
    Texture();
    /// Row-major texels, row 0 the image's top row; std::invalid_argument unless width, height > 0 and the count fits.
    Texture(int width, int height, std::vector<Texel> texels);

    /// Texels per row.
    int width() const { return width_; }
    /// Rows.
    int height() const { return height_; }
    /// The texel in column x, row y (row 0 at the top); x, y must lie inside the image.
    const Texel &texel(int x, int y) const { return texels_[size_t(y) * size_t(width_) + size_t(x)]; }

    /// Filtered value at texture coordinates uv, glTF's convention: u grows to the right, v downward,
    /// (0,0) is the top-left corner of the image (so texel (x,y)'s centre is ((x+0.5)/w, (y+0.5)/h)).
    /// A non-finite coordinate reads as 0 (the left or top edge), then wraps as any other. The sampler's transform,
    /// if any, maps uv first.
    Texel sample(const Point2f &uv, const TextureSampler &s = {}) const;

    /// Per-channel minimum over all texels.
    Texel minimum() const;
    /// Per-channel maximum over all texels.
    Texel maximum() const;
    /// Per-channel mean over all texels (accumulated in double).
    Texel average() const;

private:
    int width_ = 1, height_ = 1;
    std::vector<Texel> texels_;
};

/// IEC 61966-2-1 sRGB decoding of one channel value in [0,1] (a value outside is clamped, NaN gives 0).
float srgbToLinear(float v);

/// Decodes a PNG or JPEG (8- or 16-bit, 1-4 channels: grey, grey+alpha, RGB, RGBA) held in memory;
/// `name` (a file path, "data URI", "buffer view 3" ...) starts the one-line InputError message on failure
/// (ResourceError where the texels do not fit in memory).
Texture decodeTexture(const unsigned char *bytes, size_t size, TextureEncoding encoding, const std::string &name);

/// Reads and decodes an image file: PNG or JPEG as decodeTexture, or OpenEXR (by its signature), whose float R, G, B
/// (or Y) and A channels are the texels as they are (`encoding` does not apply; missing colour channels read 0,
/// alpha 1; a negative or non-finite value is refused). InputError naming the file when it is missing or not an image.
Texture loadTexture(const std::string &path, TextureEncoding encoding);

} // namespace trc
