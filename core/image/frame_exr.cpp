#include "core/image/frame_exr.h"

namespace trc {

void writeFrameExr(const Image &colour, const Image &albedo, const Image &normal, const std::string &path) {
    writeExr({{kColorChannels, &colour}, {kAlbedoChannels, &albedo}, {kNormalChannels, &normal}}, path);
}

} // namespace trc
