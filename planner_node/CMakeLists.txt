# planner_node: DT-RRT over DDS.
if(NOT TARGET dtrrt::transport OR NOT TARGET dtrrt::runtime)
  return()
endif()
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)

# The logic, without DDS, so that tests can drive it directly.
add_library(dtrrt_planner_logic src/executive.cpp src/executive_stop.cpp src/executive_diagnose.cpp)
add_library(dtrrt::planner_logic ALIAS dtrrt_planner_logic)
target_include_directories(dtrrt_planner_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(fmt REQUIRED)
target_link_libraries(dtrrt_planner_logic PUBLIC dtrrt::core PRIVATE fmt::fmt dtrrt::warnings)

# The one conversion point between wire and core types, on its own so that tests can feed it bad messages.
add_library(dtrrt_planner_adapter src/planner_adapter.cpp)
add_library(dtrrt::planner_adapter ALIAS dtrrt_planner_adapter)
target_link_libraries(dtrrt_planner_adapter PUBLIC dtrrt::planner_logic dtrrt::runtime dtrrt::transport
  PRIVATE dtrrt::warnings)

add_executable(planner_node
  src/main.cpp
  src/planner_node.cpp
  src/planner_params.cpp)
target_link_libraries(planner_node PRIVATE dtrrt::eval dtrrt::planner_adapter dtrrt::planner_logic dtrrt::runtime
  dtrrt::transport spdlog::spdlog CLI11::CLI11 dtrrt::warnings)
