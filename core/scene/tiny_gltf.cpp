// tinygltf's implementation, compiled once into trc_scene from Debian's header (libtinygltf-dev), with
// Debian's nlohmann json. Its options are trc_scene's compile definitions (core/scene/CMakeLists.txt):
// no image decoding or writing, since textures are not modelled yet (core/scene/gltf_loader.h).
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
