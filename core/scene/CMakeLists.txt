# core/scene: The scene: JSON, OBJ and glTF loading (materials from a factory table), the BSDF interface, animation, camera, rays.
add_library(trc_scene STATIC animation.cpp camera.cpp gltf_loader.cpp gltf_sampler.cpp obj_loader.cpp ray.cpp scene.cpp texture_library.cpp tiny_gltf.cpp)
target_link_libraries(trc_scene PUBLIC trc_util trc_image PRIVATE tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json)
# tinygltf (libtinygltf-dev) is used as a header: tiny_gltf.cpp compiles its implementation with these options,
# so the sanitizer and fuzz builds instrument it too. Textures are not modelled: no stb_image decoding or writing.
target_include_directories(trc_scene SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
target_compile_definitions(trc_scene PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)
