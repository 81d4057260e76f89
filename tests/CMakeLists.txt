# Catch2 v2 tests, one file per concept, registered with ctest one test case each.
find_package(Catch2 REQUIRED)
include(Catch)

add_executable(trc_tests
  test_animation.cpp test_camera.cpp test_accel.cpp test_brdf.cpp test_brdf_sampling.cpp test_image.cpp test_path_tracer.cpp test_scene.cpp
  test_bad_input.cpp test_render.cpp test_cli.cpp test_effects.cpp
  test_sh_basis.cpp test_sh_rotation.cpp test_sh_projection.cpp test_sh_brdf.cpp)
target_link_libraries(trc_tests PRIVATE trc_app Catch2::Catch2WithMain)
target_compile_definitions(trc_tests PRIVATE
  TRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRC_EXECUTABLE="$<TARGET_FILE:trc>")
add_dependencies(trc_tests trc)
catch_discover_tests(trc_tests)
