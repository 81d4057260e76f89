# apps: the single `trc` executable. Its commands live in trc_app so tests can link them.
add_library(trc_app STATIC options.cpp render_settings.cpp render_command.cpp info_command.cpp diff_command.cpp
  sh_timing.cpp sh_table_command.cpp bench_command.cpp bench_sh.cpp bench_pt.cpp bench_cache.cpp bench_rays.cpp bench_frame.cpp frame_profile.cpp
  compare_command.cpp checkpoint.cpp)
target_include_directories(trc_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(trc_app PUBLIC trc_radiance trc_brdf_sh trc_core)

add_executable(trc main.cpp)
target_link_libraries(trc PRIVATE trc_app)
