// libFuzzer harness: the glTF loader (core/scene/gltf_loader.h: the GLB container,
// the JSON and buffer checks, tinygltf, accessors, the node hierarchy, animation
// sampling, materials, camera and lights) must reject any input with an
// InputError (or accept it), never crash, hang or trip a sanitizer.
#include "core/util/error.h"
#include "brdf/material_table.h"
#include "core/scene/gltf_loader.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const std::string bytes(reinterpret_cast<const char *>(data), size);
    // GLB when it starts like one; buffer URIs resolve against the corpus folder, so .bin seeds there are reachable.
    const std::string path = bytes.compare(0, 4, "glTF") == 0 ? TRC_FUZZ_CORPUS "/gltf/fuzz.glb" : TRC_FUZZ_CORPUS "/gltf/fuzz.gltf";
    try {
        trc::SceneOptions options;
        options.fps = 8; // fewer frames a run: animations still sampled
        trc::parseGltf(bytes, path, trc::materialTable(), options, false);
    } catch (const trc::InputError &) {
    }
    return 0;
}
