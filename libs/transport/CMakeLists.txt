# dtrrt::transport: one participant per process, typed endpoints, QoS by purpose, two vendor backends.
# Each backend is its own library so that the two sets of generated headers (same file names) never meet.
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
# The security files are checked with OpenSSL before a participant is made (both vendors' plugins use it too).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

foreach(vendor cyclonedds fastdds)
  add_library(dtrrt_transport_${vendor} STATIC)
  target_include_directories(dtrrt_transport_${vendor} PRIVATE include)
  target_link_libraries(dtrrt_transport_${vendor} PRIVATE dtrrt::base dtrrt::idl_${vendor} dtrrt::idl_app spdlog::spdlog
    dtrrt::warnings)
  set_target_properties(dtrrt_transport_${vendor} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
target_sources(dtrrt_transport_cyclonedds PRIVATE src/cyclonedds/backend.cpp)
target_sources(dtrrt_transport_fastdds PRIVATE src/fastdds/backend.cpp src/fastdds/participant_qos.cpp)

add_library(dtrrt_transport STATIC src/cli.cpp src/options.cpp src/qos.cpp src/participant.cpp src/ros_graph.cpp src/security.cpp
  src/socket_buffers.cpp)
dtrrt_flag_parsing_sources(src/cli.cpp)
target_include_directories(dtrrt_transport PUBLIC include)
target_link_libraries(dtrrt_transport
  PUBLIC dtrrt::base dtrrt::idl_app spdlog::spdlog CLI11::CLI11
  PRIVATE dtrrt_transport_fastdds dtrrt_transport_cyclonedds OpenSSL::Crypto dtrrt::warnings)
set_target_properties(dtrrt_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(dtrrt::transport ALIAS dtrrt_transport)
