# libFuzzer harnesses, one per reader of untrusted text or bytes. Built with
# clang under ASan + UBSan (TRIGRASP_BUILD_FUZZ); docs/testing.md says how to
# run them. Each harness also replays its committed seed corpus once as a
# ctest test, so a crash once found stays fixed.
find_package(nlohmann_json 3 REQUIRED)

# Without TRIGRASP_BUILD_FUZZ (any other build with tests) each harness is an
# object library outside `all`: nothing builds it, but compile_commands.json
# has its flags, so .ci/tidy-check checks it in a GCC build too.
function(trigrasp_add_fuzzer name)
  if(NOT TRIGRASP_BUILD_FUZZ)
    add_library(${name} OBJECT EXCLUDE_FROM_ALL ${name}.cpp)
    target_link_libraries(${name} PRIVATE trigrasp_options)
    target_compile_definitions(${name} PRIVATE TRIGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    return()
  endif()
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE trigrasp_options)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE TRIGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # -runs=0 with a folder executes every corpus file once and stops.
  add_test(NAME ${name}_corpus COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(${name}_corpus PROPERTIES LABELS unit)
endfunction()

trigrasp_add_fuzzer(fuzz_object_csv)
target_link_libraries(fuzz_object_csv PRIVATE trigrasp::planner)

trigrasp_add_fuzzer(fuzz_experiment_spec)
target_link_libraries(fuzz_experiment_spec PRIVATE trigrasp::experiment)

trigrasp_add_fuzzer(fuzz_silhouette_png)
# Its image-description mode writes PNGs with the tests' libpng writer.
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
target_link_libraries(fuzz_silhouette_png PRIVATE trigrasp::silhouette PNG::PNG ZLIB::ZLIB)
target_include_directories(fuzz_silhouette_png PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# The command-line value parsers: option_values.hpp (planner) and
# --contacts (simulate_report.hpp).
trigrasp_add_fuzzer(fuzz_cli_numbers)
target_link_libraries(fuzz_cli_numbers PRIVATE trigrasp::sim_report)
