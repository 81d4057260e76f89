#include "core/image/image.h"

#include "core/util/atomic_file.h"
#include "core/util/error.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <stb_image_write.h>

#include <cstdint>
#include <stdexcept>

namespace trc {

void writeExr(const std::vector<ExrLayer> &layers, const std::string &path) {
    if (layers.empty()) throw std::invalid_argument("writeExr: no layers for " + path);
    const int w = layers[0].image->width, h = layers[0].image->height;
    for (const ExrLayer &l : layers)
        if (l.image->width != w || l.image->height != h) throw std::invalid_argument("writeExr: layers of different sizes for " + path);
    writeAtomically(path, [&](const std::string &tmp) {
        Imf::Header header(w, h);
        Imf::FrameBuffer fb;
        const size_t xStride = sizeof(Color3f), yStride = xStride * size_t(w);
        for (const ExrLayer &l : layers) {
            char *base = const_cast<char *>(reinterpret_cast<const char *>(l.image->pixels.data()));
            for (int c = 0; c < 3; ++c) {
                if (l.channels[size_t(c)].empty()) continue; // a layer of fewer than three channels
                header.channels().insert(l.channels[size_t(c)], Imf::Channel(Imf::FLOAT));
                fb.insert(l.channels[size_t(c)], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride));
            }
        }
        Imf::OutputFile file(tmp.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(h);
    });
}

Image readExr(const std::string &path, const ExrChannels &channels) {
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
        Image image(w, h);
        Imf::FrameBuffer fb;
        const size_t xStride = sizeof(Color3f), yStride = xStride * size_t(w);
        char *base = reinterpret_cast<char *>(image.pixels.data()) - (size_t(dw.min.x) * xStride + size_t(dw.min.y) * yStride);
        for (int c = 0; c < 3; ++c)
            if (!channels[size_t(c)].empty()) fb.insert(channels[size_t(c)], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xStride, yStride, 1, 1, 0.0));
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        return image;
    } catch (const std::exception &e) {
        throw InputError(path + ": cannot read EXR image (" + e.what() + ")");
    }
}

std::vector<std::string> exrChannelNames(const std::string &path) {
    try {
        Imf::InputFile file(path.c_str());
        std::vector<std::string> names;
        for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) names.emplace_back(it.name());
        return names;
    } catch (const std::exception &e) {
        throw InputError(path + ": cannot read EXR image (" + e.what() + ")");
    }
}

float linearToSrgb(float v) {
    if (!(v > 0.0f)) return 0.0f; // also NaN
    v = std::min(v, 1.0f);
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

void writePng(const Image &image, const std::string &path, float exposureStops) {
    const float scale = std::exp2(exposureStops);
    std::vector<uint8_t> bytes(size_t(image.width) * size_t(image.height) * 3);
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) bytes[3 * i + size_t(c)] = uint8_t(std::lround(255.0f * linearToSrgb(scale * image.pixels[i][c])));
    writeAtomically(path, [&](const std::string &tmp) {
        if (!stbi_write_png(tmp.c_str(), image.width, image.height, 3, bytes.data(), image.width * 3))
            throw std::runtime_error("cannot write PNG " + tmp);
    });
}

} // namespace trc
