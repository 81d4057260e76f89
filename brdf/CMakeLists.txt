# brdf: BSDFs in the local shading frame, and their SH projections (trc_brdf_sh, which uses radiance/'s trc_sh).
add_library(trc_brdf STATIC diffuse.cpp phong.cpp ggx.cpp)
target_include_directories(trc_brdf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trc_brdf PUBLIC Eigen3::Eigen)

add_library(trc_brdf_sh STATIC brdf_sh_table.cpp)
target_link_libraries(trc_brdf_sh PUBLIC trc_brdf trc_sh)
