# Catch2 v2 tests, one file per concept, registered with ctest one test case each.
find_package(Catch2 REQUIRED)
include(Catch)

add_executable(trc_tests
  test_animation.cpp test_camera.cpp test_accel.cpp test_brdf.cpp test_brdf_sampling.cpp test_image.cpp test_path_tracer.cpp test_scene.cpp
  test_bad_input.cpp test_render.cpp test_cli.cpp test_effects.cpp
  test_sh_basis.cpp test_sh_rotation.cpp test_sh_projection.cpp test_sh_brdf.cpp test_irradiance_cache.cpp test_radiance_cache.cpp test_hard_scenes.cpp
  test_ray_timing.cpp
  test_compare.cpp test_temporal.cpp test_flicker.cpp test_resume.cpp)
target_link_libraries(trc_tests PRIVATE trc_app Catch2::Catch2WithMain)
target_compile_definitions(trc_tests PRIVATE
  TRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRC_EXECUTABLE="$<TARGET_FILE:trc>")
add_dependencies(trc_tests trc)
catch_discover_tests(trc_tests)

# Mitsuba 3 reference checks (tools/*.py), run with the project's venv (setup.sh creates it).
# TRC_PYTHON may point at another venv with the same requirements (tools/requirements.txt).
set(TRC_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python of the tools venv (Mitsuba 3 tests)")
set(TRC_VENV_PYTHON "${TRC_PYTHON}")
if(EXISTS "${TRC_VENV_PYTHON}")
  add_test(NAME mitsuba_scene_orientation
    COMMAND ${TRC_VENV_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_mitsuba_scene.py
            --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/mitsuba-orientation)
  add_test(NAME mitsuba_reference_quick
    COMMAND ${TRC_VENV_PYTHON} ${PROJECT_SOURCE_DIR}/tools/validate_reference.py --quick
            --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/mitsuba-quick)
  set_tests_properties(mitsuba_scene_orientation mitsuba_reference_quick PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
else()
  message(STATUS "trc: Mitsuba reference tests skipped: ${TRC_VENV_PYTHON} not found (run ./setup.sh to create the venv)")
endif()
