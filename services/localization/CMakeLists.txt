# Localization replay: the pose-log format (Protobuf, generated at build time), the noise/latency/rate model
# and the replay schedule as a pure library; the process joins once the transport layer exists.
find_package(Protobuf REQUIRED)

set(pose_log_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${pose_log_gen_dir})
add_library(dtrrt_pose_log_proto STATIC)
protobuf_generate(TARGET dtrrt_pose_log_proto LANGUAGE cpp
  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/proto/pose_log.proto
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/proto
  PROTOC_OUT_DIR ${pose_log_gen_dir})
# protobuf_generate keeps the .proto path relative to this directory: include "proto/pose_log.pb.h".
target_include_directories(dtrrt_pose_log_proto PUBLIC ${pose_log_gen_dir})
target_link_libraries(dtrrt_pose_log_proto PUBLIC protobuf::libprotobuf)
set_target_properties(dtrrt_pose_log_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(dtrrt_localization_logic
  src/pose_estimator.cpp
  src/pose_log.cpp
  src/pose_log_writer.cpp
  src/replay_schedule.cpp)
add_library(dtrrt::localization_logic ALIAS dtrrt_localization_logic)
target_include_directories(dtrrt_localization_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dtrrt_localization_logic PUBLIC dtrrt::base dtrrt::core PRIVATE dtrrt_pose_log_proto dtrrt::warnings)

# The process needs the transport layer; it joins once that is in the build.
if(TARGET dtrrt::transport)
  find_package(CLI11 REQUIRED)
  # Everything but main(), so that tests can use the parameters and the adapter.
  add_library(dtrrt_localization_node
    src/live_localization.cpp
    src/localization_adapter.cpp
    src/localization_node.cpp
    src/localization_params.cpp
    src/replay.cpp)
  add_library(dtrrt::localization_node ALIAS dtrrt_localization_node)
  target_include_directories(dtrrt_localization_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(dtrrt_localization_node PUBLIC dtrrt::localization_logic dtrrt::runtime
    dtrrt::transport PRIVATE dtrrt_pose_log_proto dtrrt::warnings)
  add_executable(localization src/main.cpp)
  target_link_libraries(localization PRIVATE dtrrt::localization_node CLI11::CLI11 dtrrt::warnings)
endif()
