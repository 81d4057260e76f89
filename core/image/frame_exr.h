// The EXR file of one rendered frame (OUT/frame_NNNN.exr): the colour in R, G,
// B and the denoiser's auxiliary layers, named as multi-layer EXR readers
// (OIDN users, Blender, Nuke) group them: layer "albedo" (albedo.R, albedo.G,
// albedo.B) and layer "normal" (normal.X, normal.Y, normal.Z). docs/usage.md
// describes the layers.
#pragma once

#include "core/image/image.h"

namespace trc {

/// The first hits' albedo (docs/algorithms.md §8.4).
inline const ExrChannels kAlbedoChannels{"albedo.R", "albedo.G", "albedo.B"};
/// The first hits' world-space shading normal, x, y, z (docs/algorithms.md §8.4).
inline const ExrChannels kNormalChannels{"normal.X", "normal.Y", "normal.Z"};

/// Writes a frame's colour, albedo and normal images, all of one size, into one EXR (atomically).
void writeFrameExr(const Image &colour, const Image &albedo, const Image &normal, const std::string &path);

} // namespace trc
