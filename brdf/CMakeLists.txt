# brdf: BSDFs in the local shading frame (and, later, their SH projections).
add_library(trc_brdf STATIC diffuse.cpp phong.cpp ggx.cpp)
target_include_directories(trc_brdf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trc_brdf PUBLIC Eigen3::Eigen)
