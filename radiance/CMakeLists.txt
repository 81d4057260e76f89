# radiance: what a scene needs cached (effects), and later SH, records, caches, temporal.
# trc_sh (SH basis, projection, rotation) depends on Eigen only, so brdf/ can use it too.
add_library(trc_sh STATIC gauss_legendre.cpp sh_projection.cpp sh_rotation.cpp)
target_include_directories(trc_sh PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trc_sh PUBLIC Eigen3::Eigen)

add_library(trc_radiance STATIC effects.cpp cache_plan.cpp hemisphere.cpp weights.cpp record_octree.cpp irradiance_cache.cpp irradiance_gather.cpp radiance_record.cpp sh_gradient.cpp radiance_gather.cpp radiance_cache.cpp cache_mode.cpp shading_plan.cpp temporal.cpp reprojection.cpp temporal_record.cpp temporal_cache.cpp)
target_include_directories(trc_radiance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trc_radiance PUBLIC trc_core trc_sh trc_brdf_sh)
