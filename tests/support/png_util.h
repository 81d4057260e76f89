// PNG files for the texture tests, encoded with stb_image_write (Debian's libstb, which trc links).
#pragma once

#include <stb/stb_image_write.h>

#include <string>
#include <vector>

namespace trc::test {

/// A w x h PNG of `channels` 8-bit channels per pixel, rows top first.
inline std::string pngBytes(int w, int h, int channels, const std::vector<unsigned char> &pixels) {
    std::string out;
    stbi_write_png_to_func([](void *ctx, void *data, int size) { static_cast<std::string *>(ctx)->append(static_cast<const char *>(data), size_t(size)); },
                           &out, w, h, channels, pixels.data(), w * channels);
    return out;
}

} // namespace trc::test
