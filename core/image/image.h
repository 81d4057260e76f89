// Linear RGB float images, OpenEXR and tone-mapped PNG files.
#pragma once

#include "core/util/math.h"

#include <array>
#include <string>
#include <vector>

namespace trc {

struct Image {
    int width = 0, height = 0;
    std::vector<Color3f> pixels; ///< row-major, row 0 at the top

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(size_t(w) * size_t(h), Color3f::Zero()) {}
    Color3f &at(int x, int y) { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
    const Color3f &at(int x, int y) const { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
};

/// The names of the three channels an image is stored in, in an EXR file.
using ExrChannels = std::array<std::string, 3>;
/// The colour: R, G, B (the default layer every EXR reader shows).
inline const ExrChannels kColorChannels{"R", "G", "B"};

/// An image stored as three channels of an EXR file (fewer where names are empty: those channels are not written).
struct ExrLayer {
    ExrChannels channels;
    const Image *image = nullptr;
};

/// Writes 32-bit float channels of layers of one size into one file (atomically).
void writeExr(const std::vector<ExrLayer> &layers, const std::string &path);
/// Writes 32-bit float R, G, B channels (atomically).
inline void writeExr(const Image &image, const std::string &path) { writeExr({{kColorChannels, &image}}, path); }
/// Reads three channels of an EXR as float, R, G, B unless named; missing channels (and empty names) read as 0.
/// Throws InputError naming the file when it cannot be read.
Image readExr(const std::string &path, const ExrChannels &channels = kColorChannels);
/// The names of an EXR file's channels, sorted (InputError naming the file when it cannot be read).
std::vector<std::string> exrChannelNames(const std::string &path);

/// sRGB transfer function (IEC 61966-2-1) of a linear value, clamped to [0, 1].
float linearToSrgb(float v);
/// 8-bit sRGB preview: exposure 2^stops, clamp, sRGB transfer (atomically).
void writePng(const Image &image, const std::string &path, float exposureStops = 0.0f);

} // namespace trc
