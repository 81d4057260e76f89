# libFuzzer harnesses (configure with clang++ and -DTRC_FUZZ=ON, e.g. the `fuzz` preset;
# tools/fuzz builds and runs them). The whole build then carries fuzzer coverage and
# address + undefined sanitizers.
foreach(target fuzz_scene fuzz_obj fuzz_gltf)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE trc_brdf)
  target_compile_definitions(${target} PRIVATE TRC_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
