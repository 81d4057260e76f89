# radiance: what a scene needs cached (effects), and later SH, records, caches, temporal.
add_library(trc_radiance STATIC effects.cpp)
target_include_directories(trc_radiance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trc_radiance PUBLIC trc_core)
