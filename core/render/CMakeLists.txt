# core/render: Embree tracing, emitters, shading points, first-hit AOVs, the tile renderer and the path tracer.
add_library(trc_render STATIC accel.cpp aov.cpp emitters.cpp path_tracer.cpp ray_timing.cpp renderer.cpp shading.cpp)
target_link_libraries(trc_render PUBLIC trc_scene trc_image embree TBB::tbb)
