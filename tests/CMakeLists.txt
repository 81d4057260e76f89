# Catch2 v2 tests, one file per concept, registered with ctest one test case each.
find_package(Catch2 REQUIRED)
include(Catch)

# Sources mirror the source tree: tests/<folder>/test_<concept>.cpp; tests/support/ holds shared helpers.
add_executable(trc_tests
  apps/bench/test_ray_timing.cpp
  apps/cli/test_bad_input.cpp
  apps/cli/test_cli.cpp
  apps/render/test_frame_layers.cpp
  apps/render/test_render_options.cpp
  apps/render/test_out_of_memory.cpp
  apps/render/test_records_file.cpp
  apps/render/test_resume.cpp
  apps/test_compare.cpp
  apps/test_export.cpp
  brdf/test_brdf.cpp
  brdf/test_brdf_sampling.cpp
  brdf/test_roughness_sh_table.cpp
  brdf/test_sh_brdf.cpp
  brdf/test_textured_material.cpp
  core/image/test_flicker.cpp
  core/image/test_image.cpp
  core/image/test_texture.cpp
  core/render/test_accel.cpp
  core/render/test_aov.cpp
  core/render/test_path_tracer.cpp
  core/render/test_render.cpp
  core/render/test_spot_light.cpp
  core/scene/test_animation.cpp
  core/scene/test_camera.cpp
  core/scene/test_gltf_loader.cpp
  core/scene/test_scene.cpp
  core/scene/test_scene_textures.cpp
  core/sh/test_sh_basis.cpp
  core/sh/test_sh_projection.cpp
  core/sh/test_sh_rotation.cpp
  radiance/glossy/test_radiance_cache.cpp
  radiance/glossy/test_ringing.cpp
  radiance/irradiance/test_irradiance_cache.cpp
  radiance/modes/test_hard_scenes.cpp
  radiance/modes/test_lookup_rate.cpp
  radiance/modes/test_placement.cpp
  radiance/modes/test_textures.cpp
  radiance/plan/test_effects.cpp
  radiance/temporal/test_change_detection.cpp
  radiance/temporal/test_gather_update.cpp
  radiance/temporal/test_record_store.cpp
  radiance/temporal/test_serialization.cpp
  radiance/temporal/test_temporal.cpp)
# stb (stb_image_write) writes the PNGs and JPEGs test_texture.cpp decodes.
target_link_libraries(trc_tests PRIVATE trc_app Catch2::Catch2WithMain PkgConfig::STB)
# Every test file parses Catch2, Eigen and nlohmann::json: parsed once into a precompiled header instead (CI's two
# builds of the tests on 2 cores).
target_precompile_headers(trc_tests PRIVATE <catch2/catch.hpp> <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)
# Mitsuba 3 reference checks (tools/*.py), run with the project's venv (setup.sh creates it).
# TRC_PYTHON may point at another venv with the same requirements (tools/requirements.txt).
set(TRC_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python of the tools venv (Mitsuba 3 tests)")
target_compile_definitions(trc_tests PRIVATE
  TRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRC_EXECUTABLE="$<TARGET_FILE:trc>"
  TRC_PYTHON="${TRC_PYTHON}")
add_dependencies(trc_tests trc)
catch_discover_tests(trc_tests)

# The layering test: no source file includes a folder above its own (tests/layering.py),
# and the checker itself catches an upward, a sideways and a dangling include.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering.py --self-test)

# The algorithm-reference test: every "docs/algorithms.md §N.N" a file cites is a heading of docs/algorithms.md, and no
# file refers to material outside the repository (tests/algorithm_refs.py); the checker itself catches a dangling reference.
add_test(NAME algorithm_references COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/algorithm_refs.py ${PROJECT_SOURCE_DIR})
add_test(NAME algorithm_references_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/algorithm_refs.py --self-test)
# No TEST_CASE name holds a ';', which catch_discover_tests would split into pieces that run nothing (tests/test_names.py).
add_test(NAME test_names COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_names.py ${PROJECT_SOURCE_DIR})
add_test(NAME test_names_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_names.py --self-test)

# The venv tests (TRC_PYTHON above).
# Registered with or without the venv: without it they report "not run" (skipped), and under CI=true they fail.
set(TRC_VENV_TEST sh ${CMAKE_CURRENT_SOURCE_DIR}/venv_test.sh ${TRC_PYTHON})
add_test(NAME mitsuba_scene_orientation
  COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_mitsuba_scene.py
          --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/mitsuba-orientation)
# The trcphong plugin (tools/mitsuba_phong.py) against trc's modified Phong: eval, albedo, sampler, renders.
add_test(NAME mitsuba_phong_plugin
  COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_mitsuba_phong.py --out ${CMAKE_BINARY_DIR}/mitsuba-phong)
add_test(NAME mitsuba_reference_quick
  COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/validate_reference.py --quick
          --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/mitsuba-quick)
# The Catch2 cases that run tools/ in the venv are hidden from discovery ([.venv]) and run here.
add_test(NAME flicker_tool_agrees_with_trc_diff
  COMMAND ${TRC_VENV_TEST} $<TARGET_FILE:trc_tests> "tools/flicker.py agrees with trc diff")
# tools/farm on a Dask cluster of real processes on 127.0.0.1 (tools/test_farm.py): one case a test, one at a time.
foreach(case same-pixels kill-worker kill-client bad-input)
  add_test(NAME farm_${case}
    COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_farm.py --case ${case}
            --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/farm-tests)
  set_tests_properties(farm_${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 RESOURCE_LOCK dask_farm)
endforeach()
# tools/report.py's HTML reports of every kind in headless Chromium through selenium (tools/test_report.py; setup.sh
# installs Debian's chromium and chromium-driver). Without the browser "not run" (skipped); under CI=true a failure.
# Its tools/farm run uses an embedded LocalCluster, so it takes the farm tests' lock.
add_test(NAME report_browser
  COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_report.py
          --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/report-tests)
set_tests_properties(report_browser PROPERTIES TIMEOUT 240 RESOURCE_LOCK dask_farm)
# tools/temporal_reuse.py on tiny still and moving sequences (tools/test_temporal_reuse.py).
add_test(NAME temporal_reuse_tool
  COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_temporal_reuse.py
          --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/temporal-reuse-tests)
# tools/denoise.py (OIDN through pyoidn) on a tiny 2-spp frame against 256 spp, and its bad input (tools/test_denoise.py).
add_test(NAME denoise_tool
  COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_denoise.py
          --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/denoise-tests)
# tools/error_split.py (band limit, interpolation, record noise per material) on a tiny glossy frame (tools/test_error_split.py).
add_test(NAME error_split_tool
  COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_error_split.py
          --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/error-split-tests)
# tools/study's OIDN competitors (Mitsuba 3 + OIDN, trc + OIDN) on a tiny study (tools/test_study_oidn.py).
add_test(NAME study_oidn
  COMMAND ${TRC_VENV_TEST} ${TRC_PYTHON} ${PROJECT_SOURCE_DIR}/tools/test_study_oidn.py
          --trc $<TARGET_FILE:trc> --out ${CMAKE_BINARY_DIR}/study-oidn-tests)
set_tests_properties(study_oidn PROPERTIES TIMEOUT 300)
set_tests_properties(mitsuba_scene_orientation mitsuba_phong_plugin mitsuba_reference_quick flicker_tool_agrees_with_trc_diff
  report_browser temporal_reuse_tool denoise_tool error_split_tool study_oidn PROPERTIES SKIP_RETURN_CODE 77)
# Label "venv": the tests of tools/ in the venv. The sanitizer suite (CMakePresets.json, asan) leaves them out: they test
# Python tools, whose C++ paths the suite covers already; the release suite runs them.
set_tests_properties(mitsuba_scene_orientation mitsuba_phong_plugin mitsuba_reference_quick flicker_tool_agrees_with_trc_diff
  farm_same-pixels farm_kill-worker farm_kill-client farm_bad-input report_browser temporal_reuse_tool denoise_tool error_split_tool
  study_oidn PROPERTIES LABELS venv)
set_tests_properties(mitsuba_scene_orientation mitsuba_phong_plugin mitsuba_reference_quick PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
