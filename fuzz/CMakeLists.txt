# libFuzzer targets (DTRRT_FUZZ=ON, clang). scripts/fuzz.sh configures build-fuzz/ with tests and benchmarks
# off and builds the fuzz_* targets only: these executables and the project libraries they link, instrumented
# by the top-level DTRRT_FUZZ flags.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DTRRT_FUZZ needs clang for libFuzzer: CC=clang-14 CXX=clang++-14")
endif()

add_custom_target(fuzzers)
function(dtrrt_add_fuzzer name)
  add_executable(fuzz_${name} ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE dtrrt::warnings)
  add_dependencies(fuzzers fuzz_${name})
endfunction()

dtrrt_add_fuzzer(map_loader map_loader.cpp)
target_link_libraries(fuzz_map_loader PRIVATE dtrrt::core)

dtrrt_add_fuzzer(pose_log pose_log.cpp)
target_link_libraries(fuzz_pose_log PRIVATE dtrrt::localization_logic)

dtrrt_add_fuzzer(node_set node_set.cpp)
target_link_libraries(fuzz_node_set PRIVATE dtrrt::launch)

dtrrt_add_fuzzer(bridge_client bridge_client.cpp)
target_link_libraries(fuzz_bridge_client PRIVATE dtrrt::bridge_logic)

# What every node does with a received sample. The simulator's and the mission's adapters are part of their
# executables, not of a library, and mapping's and localization's come without the rest of their node
# libraries (DDS, parameters, the loops), which take longer to build than all the fuzzers.
set(node_adapters sim_node/src/sim_adapter.cpp mission/src/mission_adapter.cpp
  services/mapping/src/mapping_adapter.cpp services/localization/src/localization_adapter.cpp)
list(TRANSFORM node_adapters PREPEND ${PROJECT_SOURCE_DIR}/)
add_library(dtrrt_fuzz_dds_consumers STATIC dds_consumers.cpp ${node_adapters})
target_include_directories(dtrrt_fuzz_dds_consumers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/mission/src ${PROJECT_SOURCE_DIR}/services/mapping/src
    ${PROJECT_SOURCE_DIR}/services/localization/src)
target_link_libraries(dtrrt_fuzz_dds_consumers
  PUBLIC dtrrt::idl_app
  PRIVATE dtrrt::planner_adapter dtrrt::controller_adapter dtrrt::sim_logic dtrrt::mapping_logic dtrrt::localization_logic
    dtrrt::bridge_logic dtrrt::runtime dtrrt::warnings)

# One target per vendor: each includes its own generated headers (same file names) and the backend's private
# conversion header, as the backend itself does.
foreach(vendor fastdds cyclonedds)
  dtrrt_add_fuzzer(dds_${vendor} dds_${vendor}.cpp)
  target_include_directories(fuzz_dds_${vendor} PRIVATE ${PROJECT_SOURCE_DIR}/libs/transport/src
    ${PROJECT_SOURCE_DIR}/libs/transport/include)
  target_link_libraries(fuzz_dds_${vendor} PRIVATE dtrrt_fuzz_dds_consumers dtrrt::idl_${vendor})
endforeach()

# Not a fuzzer: writes fuzz/corpus/dds (see gen_dds_seeds.cpp).
add_executable(fuzz_dds_seeds gen_dds_seeds.cpp)
target_include_directories(fuzz_dds_seeds PRIVATE ${PROJECT_SOURCE_DIR}/libs/transport/src
  ${PROJECT_SOURCE_DIR}/libs/transport/include)
target_link_libraries(fuzz_dds_seeds PRIVATE dtrrt::idl_fastdds dtrrt::idl_app dtrrt::warnings)

# Build time, for the short pass in CI. Code that is linked for its symbols but never run by a fuzzer (DDS
# participants, the launcher's supervisor, the RRT baseline), or run but not under test (Foxglove's
# generated encoders), is built without instrumentation at -O0: a quarter of the time. A file renamed here is
# only built slower.
foreach(target dtrrt_transport dtrrt_transport_fastdds dtrrt_transport_cyclonedds dtrrt_foxglove_proto)
  target_compile_options(${target} PRIVATE -O0 -fno-sanitize=all)
endforeach()
function(dtrrt_fuzz_plain_sources dir)
  set(files ${ARGN})
  list(TRANSFORM files PREPEND ${PROJECT_SOURCE_DIR}/${dir}/)
  set_source_files_properties(${files} DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}
    PROPERTIES COMPILE_OPTIONS "-O0;-fno-sanitize=all")
endfunction()
dtrrt_fuzz_plain_sources(tools/launch supervisor.cpp child_process.cpp output.cpp)
dtrrt_fuzz_plain_sources(libs/runtime src/param_binder.cpp)
dtrrt_fuzz_plain_sources(libs/core src/rrt.cpp src/scenario.cpp)
# fastddsgen's files all parse the same heavy Fast DDS headers: one unit instead. protoc's cannot share a
# unit (same static names), but they can share the parsed protobuf headers.
set_target_properties(dtrrt_idl_fastdds PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_precompile_headers(dtrrt_foxglove_proto PRIVATE <google/protobuf/generated_message_reflection.h>
  <google/protobuf/wire_format.h> <google/protobuf/extension_set.h>)
