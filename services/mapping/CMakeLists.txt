# Pure mapping logic: obstacle layer over a static map, ray tracing, update regions. No DDS.
add_library(dtrrt_mapping_logic
  src/obstacle_layer.cpp
  src/ray_trace.cpp
  src/update_regions.cpp)
add_library(dtrrt::mapping_logic ALIAS dtrrt_mapping_logic)
target_include_directories(dtrrt_mapping_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Public: the layer's interface is in the core's grid and pose types.
target_link_libraries(dtrrt_mapping_logic PUBLIC dtrrt::core PRIVATE dtrrt::warnings)

# The process needs the transport layer and the core's map loader; it joins once both are in the build.
if(TARGET dtrrt::transport AND TARGET dtrrt::core)
  find_package(CLI11 REQUIRED)
  # Everything but main(), so that tests can use the parameters and the adapter.
  add_library(dtrrt_mapping_node
    src/mapping_adapter.cpp
    src/mapping_node.cpp
    src/mapping_params.cpp)
  add_library(dtrrt::mapping_node ALIAS dtrrt_mapping_node)
  target_include_directories(dtrrt_mapping_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(dtrrt_mapping_node PUBLIC dtrrt::mapping_logic dtrrt::runtime dtrrt::core
    dtrrt::transport PRIVATE dtrrt::warnings)
  add_executable(mapping src/main.cpp)
  target_link_libraries(mapping PRIVATE dtrrt::mapping_node CLI11::CLI11 dtrrt::warnings)
endif()
