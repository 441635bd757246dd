# Pure mapping logic: obstacle layer over a static map, ray tracing, update regions. No DDS.
add_library(dtrrt_mapping_logic
  src/obstacle_layer.cpp
  src/ray_trace.cpp
  src/update_regions.cpp)
add_library(dtrrt::mapping_logic ALIAS dtrrt_mapping_logic)
target_include_directories(dtrrt_mapping_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dtrrt_mapping_logic PRIVATE dtrrt::warnings)
