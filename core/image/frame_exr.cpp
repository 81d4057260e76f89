#include "core/image/frame_exr.h"

namespace trc {

void writeFrameExr(const Image &colour, const Image &albedo, const Image &normal, const Image &material, const std::string &path) {
    writeExr({{kColorChannels, &colour}, {kAlbedoChannels, &albedo}, {kNormalChannels, &normal}, {kMaterialChannels, &material}}, path);
}

} // namespace trc
