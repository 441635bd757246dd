# bridge: the Foxglove WebSocket server (foxglove.websocket.v1) and the built-in web viewer, over DDS.
if(NOT TARGET dtrrt::transport OR NOT TARGET dtrrt::runtime)
  return()
endif()
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_path(DTRRT_WEBSOCKETPP_INCLUDE websocketpp/server.hpp REQUIRED)  # libwebsocketpp-dev, header-only
find_path(DTRRT_ASIO_INCLUDE asio.hpp REQUIRED)                      # libasio-dev, standalone asio
find_package(Threads REQUIRED)

# Foxglove's schemas: C++ classes to encode with, and one FileDescriptorSet per channel schema (with its
# imports) that the server sends in `advertise`, both from the same .proto files at build time.
set(proto_dir ${CMAKE_CURRENT_SOURCE_DIR}/proto)
file(GLOB foxglove_protos CONFIGURE_DEPENDS ${proto_dir}/foxglove/*.proto)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${gen_dir})
# protoc is called directly so that each file keeps the name its imports use (foxglove/X.proto).
set(foxglove_sources "")
foreach(proto IN LISTS foxglove_protos)
  get_filename_component(stem ${proto} NAME_WE)
  set(outputs ${gen_dir}/foxglove/${stem}.pb.cc ${gen_dir}/foxglove/${stem}.pb.h)
  add_custom_command(OUTPUT ${outputs}
    COMMAND protobuf::protoc -I ${proto_dir} --cpp_out=${gen_dir} foxglove/${stem}.proto
    DEPENDS ${proto} protobuf::protoc
    COMMENT "protoc foxglove/${stem}.proto")
  list(APPEND foxglove_sources ${gen_dir}/foxglove/${stem}.pb.cc)
endforeach()
add_library(dtrrt_foxglove_proto STATIC ${foxglove_sources})
target_include_directories(dtrrt_foxglove_proto SYSTEM PUBLIC ${gen_dir})
target_link_libraries(dtrrt_foxglove_proto PUBLIC protobuf::libprotobuf)

set(channel_schemas Grid FrameTransform PoseInFrame PosesInFrame SceneUpdate LaserScan)
set(schema_entries "")
set(schema_sets "")
foreach(schema IN LISTS channel_schemas)
  set(out ${gen_dir}/foxglove.${schema}.fds)
  add_custom_command(OUTPUT ${out}
    COMMAND protobuf::protoc -I ${proto_dir} -I ${Protobuf_INCLUDE_DIRS} --include_imports
      --descriptor_set_out=${out} foxglove/${schema}.proto
    DEPENDS ${foxglove_protos}
    COMMENT "FileDescriptorSet of foxglove.${schema}")
  list(APPEND schema_entries "foxglove.${schema}=${out}")
  list(APPEND schema_sets ${out})
endforeach()
set(embed ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_files.cmake)
# A list would be split into arguments on the way to the script: "|" separates the entries instead.
string(REPLACE ";" "|" schema_files "${schema_entries}")
add_custom_command(OUTPUT ${gen_dir}/embedded_schemas.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${gen_dir}/embedded_schemas.cpp -DNAMESPACE=dtrrt::bridge::schemas
    "-DFILES=${schema_files}" -P ${embed}
  DEPENDS ${schema_sets} ${embed}
  COMMENT "Embedding the channel schemas" VERBATIM)

# The viewer: every file of web/, served as it is.
file(GLOB web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(web_entries "")
foreach(path IN LISTS web_files)
  get_filename_component(name ${path} NAME)
  list(APPEND web_entries "${name}=${path}")
endforeach()
string(REPLACE ";" "|" web_files_arg "${web_entries}")
add_custom_command(OUTPUT ${gen_dir}/embedded_web.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${gen_dir}/embedded_web.cpp -DNAMESPACE=dtrrt::bridge::web
    "-DFILES=${web_files_arg}" -P ${embed}
  DEPENDS ${web_files} ${embed}
  COMMENT "Embedding the web viewer" VERBATIM)

# The protocol and the conversions, without sockets or DDS threads, so that tests can drive them.
add_library(dtrrt_bridge_logic STATIC
  src/ws_protocol.cpp
  src/foxglove_adapter.cpp
  src/channels.cpp
  ${gen_dir}/embedded_schemas.cpp)
target_include_directories(dtrrt_bridge_logic PUBLIC src)
target_link_libraries(dtrrt_bridge_logic PUBLIC dtrrt::base dtrrt::runtime dtrrt::transport dtrrt_foxglove_proto
  nlohmann_json::nlohmann_json PRIVATE dtrrt::warnings)
add_library(dtrrt::bridge_logic ALIAS dtrrt_bridge_logic)

# websocketpp 0.8.2 (Debian's) is C++17: C++20 rejects its template-id constructors. Only the server's file
# includes it, so only that file is compiled as C++17; its interface is plain C++17 types.
add_library(dtrrt_bridge_ws STATIC src/ws_server.cpp ${gen_dir}/embedded_web.cpp)
set_target_properties(dtrrt_bridge_ws PROPERTIES CXX_STANDARD 17)
target_include_directories(dtrrt_bridge_ws SYSTEM PRIVATE ${DTRRT_WEBSOCKETPP_INCLUDE} ${DTRRT_ASIO_INCLUDE})
target_include_directories(dtrrt_bridge_ws PUBLIC src)
target_compile_definitions(dtrrt_bridge_ws PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(dtrrt_bridge_ws PUBLIC dtrrt::bridge_logic Threads::Threads PRIVATE spdlog::spdlog dtrrt::warnings)

add_executable(bridge
  src/main.cpp
  src/bridge_params.cpp
  src/bridge_node.cpp)
target_link_libraries(bridge PRIVATE dtrrt_bridge_ws dtrrt::bridge_logic dtrrt::runtime dtrrt::transport spdlog::spdlog
  CLI11::CLI11 dtrrt::warnings)
