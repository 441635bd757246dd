cmake_minimum_required(VERSION 3.25)
project(dtrrt VERSION 0.1.0 DESCRIPTION "DT-RRT kinodynamic navigation stack" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in build/bin, whatever directory defines it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(DTRRT_BUILD_TESTS "Build the test suite" ON)
option(DTRRT_BUILD_BENCHMARKS "Build the benchmarks" ON)
set(DTRRT_SANITIZE OFF CACHE STRING
  "Sanitizers (scripts/sanitize.sh): OFF, address (ASan + UBSan; ON means the same) or thread (TSan)")

# Warnings live on an interface target so that generated code is not held to them.
add_library(dtrrt_warnings INTERFACE)
add_library(dtrrt::warnings ALIAS dtrrt_warnings)
target_compile_options(dtrrt_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

if(DTRRT_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(DTRRT_SANITIZE)
  # Undefined behaviour aborts, so that the test which caused it fails.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (fuzz/, run by scripts/fuzz.sh in its own build directory): clang only. Every library
# is instrumented too, for coverage feedback and for ASan/UBSan to see into it; UB aborts so the fuzzer
# counts it as a crash.
option(DTRRT_FUZZ "Build the libFuzzer targets in fuzz/ (clang; see scripts/fuzz.sh)" OFF)
if(DTRRT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Files that only parse flags with CLI11, at start-up. CLI11 is header-only, and optimising its inline code at
# -O3 cost 12-19 s per file; -O1 halves that, and flags are parsed once.
function(dtrrt_flag_parsing_sources)
  set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS -O1)
endfunction()

# Where the shared scenarios are, for tests and benchmarks that read them in place.
set(DTRRT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The read-only shared folder (scenarios)")

if(DTRRT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

# Layers, bottom up. A directory joins the build as soon as it has a CMakeLists.txt.
foreach(dir
    libs/base libs/proc libs/core libs/eval idl libs/transport libs/runtime
    services planner_node controller_node sim_node closed_loop navigator_node mission bridge tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(DTRRT_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(DTRRT_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
# The fuzzers' short pass is not a ctest test: scripts/test.sh builds them beside the suite (build/fuzz) and
# runs each for 10 s after it.
if(DTRRT_FUZZ)
  add_subdirectory(fuzz)
endif()
include(deploy/image.cmake)
