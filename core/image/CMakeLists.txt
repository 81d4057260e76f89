# core/image: Linear RGB images (OpenEXR, PNG), the frame EXR and its layers, labels, error metrics, textures (PNG, JPEG, OpenEXR).
add_library(trc_image STATIC frame_exr.cpp image.cpp image_label.cpp image_metrics.cpp texture.cpp)
target_link_libraries(trc_image PUBLIC trc_util PRIVATE OpenEXR::OpenEXR Imath::Imath PkgConfig::STB)
