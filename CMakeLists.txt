cmake_minimum_required(VERSION 3.20)
project(trigrasp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(TRIGRASP_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(TRIGRASP_TOP_LEVEL ON)
endif()

option(TRIGRASP_WITH_BULLET "Build the Bullet engine adapter" ON)
option(TRIGRASP_WITH_MUJOCO "Build the MuJoCo engine adapter" ON)
option(TRIGRASP_BUILD_TESTS "Build the tests" ${TRIGRASP_TOP_LEVEL})
option(TRIGRASP_BUILD_BENCH "Build the benchmarks" ${TRIGRASP_TOP_LEVEL})
option(TRIGRASP_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)
# Sanitizers for every trigrasp target: empty (or OFF) for none, "address"
# for AddressSanitizer with UndefinedBehaviorSanitizer (undefined behaviour
# aborts, so a test that hits it fails), "thread" for ThreadSanitizer. ON is
# kept as an alias of "address", the meaning the option had as a boolean.
set(TRIGRASP_SANITIZE "" CACHE STRING "Sanitizers: empty/OFF, address (ASan + UBSan) or thread (TSan)")
set_property(CACHE TRIGRASP_SANITIZE PROPERTY STRINGS "" OFF address thread)
option(TRIGRASP_BUILD_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only; implies TRIGRASP_SANITIZE=address)" OFF)

# Shared compile settings for every trigrasp target.
add_library(trigrasp_options INTERFACE)
set(TRIGRASP_COMPILE_OPTIONS -Wall -Wextra -Wpedantic -ffp-contract=off)
target_compile_options(trigrasp_options INTERFACE ${TRIGRASP_COMPILE_OPTIONS})
# The flags a Release build compiles with, as the benchmarks' JSON and the
# scaling study report them ("flags"): one text for all of them.
list(JOIN TRIGRASP_COMPILE_OPTIONS " " trigrasp_compile_options_text)
set(TRIGRASP_BUILD_FLAGS_TEXT "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} ${trigrasp_compile_options_text}")
if(TRIGRASP_WARNINGS_AS_ERRORS)
  target_compile_options(trigrasp_options INTERFACE -Werror)
endif()
string(TOLOWER "${TRIGRASP_SANITIZE}" trigrasp_sanitize)
if(trigrasp_sanitize MATCHES "^(on|true|yes|1)$")
  set(trigrasp_sanitize address)
elseif(trigrasp_sanitize MATCHES "^(off|false|no|0)$")
  set(trigrasp_sanitize "")
endif()
if(TRIGRASP_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TRIGRASP_BUILD_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  if(trigrasp_sanitize STREQUAL "thread")
    message(FATAL_ERROR "TRIGRASP_BUILD_FUZZ runs under ASan + UBSan; it cannot be combined with TRIGRASP_SANITIZE=thread")
  endif()
  set(trigrasp_sanitize address)
endif()
if(trigrasp_sanitize STREQUAL "address")
  target_compile_options(trigrasp_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(trigrasp_options INTERFACE -fsanitize=address,undefined)
elseif(trigrasp_sanitize STREQUAL "thread")
  target_compile_options(trigrasp_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(trigrasp_options INTERFACE -fsanitize=thread)
elseif(NOT trigrasp_sanitize STREQUAL "")
  message(FATAL_ERROR "TRIGRASP_SANITIZE='${TRIGRASP_SANITIZE}': expected empty, OFF, ON, address or thread")
endif()
if(TRIGRASP_BUILD_FUZZ)
  # Coverage feedback for libFuzzer in every library the harnesses reach;
  # the harnesses themselves link -fsanitize=fuzzer (tests/fuzz).
  target_compile_options(trigrasp_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# The Python module (python/, docs/python.md): ON when an interpreter with its
# headers and pybind11 are found. The libraries are then position independent
# so the module can link them.
include(python/FindTrigraspPython.cmake)
option(TRIGRASP_PYTHON "Build the Python module trigrasp (pybind11)" ${TRIGRASP_PYTHON_FOUND})
if(TRIGRASP_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(cli)

if(TRIGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRIGRASP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TRIGRASP_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
elseif(TRIGRASP_BUILD_TESTS)
  add_subdirectory(tests/fuzz)  # the harnesses' compile commands only (tests/fuzz/CMakeLists.txt)
endif()
if(TRIGRASP_PYTHON)
  add_subdirectory(python)  # after the tests: its pytest suite is a ctest test
endif()
