#include "core/image/texture.h"

#include "core/util/error.h"

// Debian's libstb (PkgConfig::STB) holds stb_image's implementation, as it does stb_image_write's for image.cpp:
// STB_IMAGE_IMPLEMENTATION is defined nowhere in trc, and tinygltf compiles without stb (TINYGLTF_NO_STB_IMAGE).
#include <stb_image.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <iterator>
#include <memory>
#include <new>
#include <stdexcept>

namespace trc {

Texture::Texture() : texels_(1, Texel::Ones()) {}

Texture::Texture(int width, int height, std::vector<Texel> texels) : width_(width), height_(height), texels_(std::move(texels)) {
    if (width <= 0 || height <= 0 || int64_t(width) * height > kMaxTextureTexels || texels_.size() != size_t(width) * size_t(height))
        throw std::invalid_argument("Texture: " + std::to_string(texels_.size()) + " texels for " + std::to_string(width) + "x" +
                                    std::to_string(height));
}

namespace {

/// A coordinate brought into one period of its wrap mode, without changing which texels it reads
/// ([0,1] for Repeat, [0,2] for MirroredRepeat, clamped to [0,1] for ClampToEdge), so that the texel index
/// computed from it fits an int; a non-finite coordinate reads as 0.
float reduceCoordinate(float u, TextureWrap wrap) {
    if (!std::isfinite(u)) return 0.0f;
    switch (wrap) {
    case TextureWrap::Repeat: return u - std::floor(u); // exact: the fractional bits of u
    case TextureWrap::MirroredRepeat: return u - 2.0f * std::floor(0.5f * u);
    case TextureWrap::ClampToEdge: break;
    }
    return clamp(u, 0.0f, 1.0f);
}

/// The texel index that index i of an n-texel axis reads under a wrap mode (docs/algorithms.md §7.7).
int wrapIndex(int i, int n, TextureWrap wrap) {
    switch (wrap) {
    case TextureWrap::Repeat: {
        const int m = i % n;
        return m < 0 ? m + n : m;
    }
    case TextureWrap::MirroredRepeat: {
        // (n-1) - mirror((i mod 2n) - n) in two halves: OpenGL 4.6 core, Coordinate Wrapping and Texel Selection; docs/algorithms.md §7.7.
        const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
        return m < n ? m : 2 * n - 1 - m;
    }
    case TextureWrap::ClampToEdge: break;
    }
    return std::clamp(i, 0, n - 1);
}

} // namespace

UvTransform UvTransform::fromOffsetRotationScale(const Vector2f &offset, float rotation, const Vector2f &scale) {
    const float c = std::cos(rotation), s = std::sin(rotation);
    UvTransform t;
    // KHR_texture_transform: uv' = T R S uv with R = [cos sin; -sin cos] in glTF's v-down uv, the sense docs/algorithms.md §7.8 derives.
    t.linear << c * scale.x(), s * scale.y(), -s * scale.x(), c * scale.y();
    t.offset = offset;
    return t;
}

UvTransform UvTransform::inverse() const {
    UvTransform t;
    t.linear = linear.inverse();
    t.offset = -(t.linear * offset);
    return t;
}

UvTransform UvTransform::after(const UvTransform &first) const {
    UvTransform t;
    t.linear = linear * first.linear;
    t.offset = linear * first.offset + offset;
    return t;
}

Texel Texture::sample(const Point2f &uvIn, const TextureSampler &s) const {
    const Point2f uv = s.transform ? s.transform->apply(uvIn) : uvIn;
    const float u = reduceCoordinate(uv.x(), s.wrapS) * float(width_), v = reduceCoordinate(uv.y(), s.wrapT) * float(height_);
    if (s.filter == TextureFilter::Nearest)
        return texel(wrapIndex(int(std::floor(u)), width_, s.wrapS), wrapIndex(int(std::floor(v)), height_, s.wrapT));
    // Bilinear weights of the four centres around (u, v): OpenGL 4.6 core, Coordinate Wrapping and Texel Selection; docs/algorithms.md §7.7.
    const float x = u - 0.5f, y = v - 0.5f, x0 = std::floor(x), y0 = std::floor(y), fx = x - x0, fy = y - y0;
    const int i0 = wrapIndex(int(x0), width_, s.wrapS), i1 = wrapIndex(int(x0) + 1, width_, s.wrapS);
    const int j0 = wrapIndex(int(y0), height_, s.wrapT), j1 = wrapIndex(int(y0) + 1, height_, s.wrapT);
    // Evaluated as nested lerps: a texel centre (fx = fy = 0) and a constant texture come back exactly.
    const Texel top = texel(i0, j0) + fx * (texel(i1, j0) - texel(i0, j0)), bottom = texel(i0, j1) + fx * (texel(i1, j1) - texel(i0, j1));
    return top + fy * (bottom - top);
}

Texel Texture::minimum() const {
    Texel m = texels_[0];
    for (const Texel &t : texels_) m = m.min(t);
    return m;
}

Texel Texture::maximum() const {
    Texel m = texels_[0];
    for (const Texel &t : texels_) m = m.max(t);
    return m;
}

Texel Texture::average() const {
    Eigen::Array4d sum = Eigen::Array4d::Zero();
    for (const Texel &t : texels_) sum += t.cast<double>();
    return (sum / double(texels_.size())).cast<float>();
}

float srgbToLinear(float v) {
    if (!(v > 0.0f)) return 0.0f; // also NaN
    v = std::min(v, 1.0f);
    // IEC 61966-2-1:1999 sRGB decoding (the inverse of linearToSrgb), docs/algorithms.md §7.7.
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

namespace {

/// The linear value of each stored channel value 0 .. maxValue: sRGB-decoded or value / maxValue.
std::vector<float> decodeTable(int maxValue, TextureEncoding encoding) {
    std::vector<float> table(size_t(maxValue) + 1);
    for (int i = 0; i <= maxValue; ++i) {
        const float v = float(i) / float(maxValue);
        table[size_t(i)] = encoding == TextureEncoding::Srgb ? srgbToLinear(v) : v;
    }
    return table;
}

/// Texels from stb's interleaved channels (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA) of type T holding 0 .. maxValue.
template <class T>
std::vector<Texel> texelsOf(const T *data, size_t count, int channels, int maxValue, TextureEncoding encoding) {
    const std::vector<float> colour = decodeTable(maxValue, encoding), alpha = decodeTable(maxValue, TextureEncoding::Linear);
    const bool grey = channels <= 2, hasAlpha = channels == 2 || channels == 4;
    std::vector<Texel> texels(count);
    for (size_t i = 0; i < count; ++i) {
        const T *p = data + i * size_t(channels);
        const float r = colour[p[0]];
        texels[i] = grey ? Texel(r, r, r, 1.0f) : Texel(r, colour[p[1]], colour[p[2]], 1.0f);
        if (hasAlpha) texels[i][3] = alpha[p[channels - 1]];
    }
    return texels;
}

/// "PNG" or "JPEG" by the bytes' signature, else null.
const char *pngOrJpeg(const unsigned char *bytes, size_t size) {
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}, kJpeg[3] = {0xff, 0xd8, 0xff};
    return size >= 8 && std::equal(kPng, kPng + 8, bytes) ? "PNG" : size >= 3 && std::equal(kJpeg, kJpeg + 3, bytes) ? "JPEG" : nullptr;
}

/// stb's reason for its last failure, or a placeholder where it gives none.
std::string stbReason() {
    const char *r = stbi_failure_reason();
    return r ? r : "no reason given";
}

} // namespace

Texture decodeTexture(const unsigned char *bytes, size_t size, TextureEncoding encoding, const std::string &name) {
    if (!bytes || size == 0) throw InputError(name + ": empty image (no bytes)");
    if (size > size_t(INT_MAX)) throw InputError(name + ": image of " + std::to_string(size) + " bytes is larger than trc reads");
    const char *kind = pngOrJpeg(bytes, size);
    if (!kind) throw InputError(name + ": not a PNG or JPEG image");
    const int len = int(size);
    int w = 0, h = 0, n = 0;
    if (!stbi_info_from_memory(bytes, len, &w, &h, &n)) {
        // stb's info tries every format and then reports only "unknown image type"; its loader stops at the format whose
        // signature matches and says why that one failed (the same header checks: it fails before any pixel is decoded).
        stbi_image_free(stbi_load_from_memory(bytes, len, &w, &h, &n, 0));
        throw InputError(name + ": cannot decode " + kind + " image (" + stbReason() + ")");
    }
    if (w <= 0 || h <= 0 || int64_t(w) * h > kMaxTextureTexels)
        throw InputError(name + ": " + kind + " image of " + std::to_string(w) + "x" + std::to_string(h) +
                         " texels is larger than trc takes (16384x16384 texels at most)");
    const bool sixteen = stbi_is_16_bit_from_memory(bytes, len) != 0;
    std::unique_ptr<void, void (*)(void *)> data(sixteen ? static_cast<void *>(stbi_load_16_from_memory(bytes, len, &w, &h, &n, 0))
                                                         : static_cast<void *>(stbi_load_from_memory(bytes, len, &w, &h, &n, 0)),
                                                 stbi_image_free);
    if (!data) throw InputError(name + ": cannot decode " + kind + " image (" + stbReason() + ")");
    if (n < 1 || n > 4 || w <= 0 || h <= 0 || int64_t(w) * h > kMaxTextureTexels)
        throw InputError(name + ": " + kind + " image decoded to " + std::to_string(w) + "x" + std::to_string(h) + " texels of " +
                         std::to_string(n) + " channels, which trc does not take");
    const size_t count = size_t(w) * size_t(h);
    try {
        std::vector<Texel> texels = sixteen ? texelsOf(static_cast<const uint16_t *>(data.get()), count, n, 65535, encoding)
                                            : texelsOf(static_cast<const uint8_t *>(data.get()), count, n, 255, encoding);
        return Texture(w, h, std::move(texels));
    } catch (const std::bad_alloc &) {
        throw ResourceError(name + ": not enough memory for a texture of " + std::to_string(w) + "x" + std::to_string(h) + " texels");
    }
}

namespace {

/// The texels of an OpenEXR file: its R, G, B (or Y) and A channels as float, missing colour channels 0, alpha 1;
/// refused before it is read when larger than kMaxTextureTexels, and after when a value is not finite or < 0.
Texture readExrTexture(const std::string &path) {
    std::vector<Texel> texels;
    int w = 0, h = 0;
    bool grey = false;
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        w = dw.max.x - dw.min.x + 1;
        h = dw.max.y - dw.min.y + 1;
        if (w <= 0 || h <= 0 || int64_t(w) * h > kMaxTextureTexels)
            throw InputError(path + ": OpenEXR image of " + std::to_string(w) + "x" + std::to_string(h) +
                             " texels is larger than trc takes (16384x16384 texels at most)");
        const Imf::ChannelList &channels = file.header().channels();
        grey = !channels.findChannel("R") && !channels.findChannel("G") && !channels.findChannel("B") && channels.findChannel("Y");
        texels.assign(size_t(w) * size_t(h), Texel(0.0f, 0.0f, 0.0f, 1.0f));
        Imf::FrameBuffer fb;
        const size_t xStride = sizeof(Texel), yStride = xStride * size_t(w);
        char *base = reinterpret_cast<char *>(texels.data()) - (int64_t(dw.min.x) * int64_t(xStride) + int64_t(dw.min.y) * int64_t(yStride));
        const char *names[4] = {grey ? "Y" : "R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c)
            if (!(grey && (c == 1 || c == 2)))
                fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride, 1, 1, c == 3 ? 1.0 : 0.0));
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
    } catch (const InputError &) {
        throw;
    } catch (const std::bad_alloc &) {
        throw ResourceError(path + ": not enough memory for a texture of " + std::to_string(w) + "x" + std::to_string(h) + " texels");
    } catch (const std::exception &e) {
        throw InputError(path + ": cannot read OpenEXR image (" + e.what() + ")");
    }
    for (size_t i = 0; i < texels.size(); ++i) {
        Texel &t = texels[i];
        if (grey) t[1] = t[2] = t[0];
        if (!(t.isFinite().all() && (t >= 0.0f).all()))
            throw InputError(path + ": texel (" + std::to_string(i % size_t(w)) + ", " + std::to_string(i / size_t(w)) +
                             ") is negative or not finite (trc's textures hold values >= 0)");
    }
    return Texture(w, h, std::move(texels));
}

} // namespace

Texture loadTexture(const std::string &path, TextureEncoding encoding) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": cannot open image file (missing or not a file)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open image file");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError(path + ": cannot read image file");
    static const char kExr[4] = {0x76, 0x2f, 0x31, 0x01}; // OpenEXR's magic number, 20000630 little-endian
    if (bytes.size() >= 4 && std::equal(kExr, kExr + 4, bytes.data())) return readExrTexture(path); // linear floats: encoding does not apply
    const auto *data = reinterpret_cast<const unsigned char *>(bytes.data());
    if (!bytes.empty() && !pngOrJpeg(data, bytes.size())) throw InputError(path + ": not a PNG, JPEG or OpenEXR image");
    return decodeTexture(data, bytes.size(), encoding, path);
}

} // namespace trc
