# core: math, scene, animation, Embree, camera, sampling, images, stats, the path tracer.
add_library(trc_core STATIC
  accel.cpp animation.cpp atomic_file.cpp binary_io.cpp camera.cpp content_hash.cpp emitters.cpp image.cpp image_label.cpp image_metrics.cpp json_reader.cpp
  obj_loader.cpp path_tracer.cpp progress.cpp ray.cpp ray_timing.cpp renderer.cpp scene.cpp shading.cpp stats.cpp threads.cpp)
target_include_directories(trc_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trc_core PUBLIC trc_brdf Eigen3::Eigen embree TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE OpenEXR::OpenEXR Imath::Imath tinyobjloader::tinyobjloader PkgConfig::STB)
