# The scene fuzzer (libFuzzer, clang only): the parser and validator sources compiled into the
# target itself, so only they carry the fuzzer's coverage instrumentation. On in the asan preset;
# ci/fuzz runs it for a bounded time.
option(SEEP_FUZZ "Build the libFuzzer scene fuzzer (needs clang)" OFF)
if(SEEP_FUZZ)
  add_executable(scene_fuzzer scene_fuzzer.cpp ${PROJECT_SOURCE_DIR}/solver/src/scene_parse.cpp
                              ${PROJECT_SOURCE_DIR}/solver/src/scene_schema.cpp)
  target_include_directories(scene_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/solver/include)
  target_link_libraries(scene_fuzzer PRIVATE seep_warnings tomlplusplus::tomlplusplus)
  target_compile_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
endif()
