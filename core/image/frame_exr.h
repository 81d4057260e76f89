// The EXR file of one rendered frame (OUT/frame_NNNN.exr): the colour in R, G,
// B and the denoiser's auxiliary layers, named as multi-layer EXR readers
// (OIDN users, Blender, Nuke) group them: layer "albedo" (albedo.R, albedo.G,
// albedo.B), layer "normal" (normal.X, normal.Y, normal.Z) and the first hits'
// material index, one channel "material.id". docs/usage.md describes the layers.
#pragma once

#include "core/image/image.h"

namespace trc {

/// The first hits' albedo (docs/algorithms.md §8.4).
inline const ExrChannels kAlbedoChannels{"albedo.R", "albedo.G", "albedo.B"};
/// The first hits' world-space shading normal, x, y, z (docs/algorithms.md §8.4).
inline const ExrChannels kNormalChannels{"normal.X", "normal.Y", "normal.Z"};

/// The first hits' majority material, its index in the scene's materials (-1: escaped), from the image's first channel
/// (docs/algorithms.md §8.4).
inline const ExrChannels kMaterialChannels{"material.id", "", ""};

/// Writes a frame's colour, albedo, normal and material images, all of one size, into one EXR (atomically).
void writeFrameExr(const Image &colour, const Image &albedo, const Image &normal, const Image &material, const std::string &path);

} // namespace trc
