# navigator_node: Nav2's NavigateToPose and NavigateThroughPoses actions in front of the planner, library
# dtrrt::navigator (the goals' rules and the navigation logic, without DDS).
find_package(fmt REQUIRED)
add_library(dtrrt_navigator src/goal_table.cpp src/navigation.cpp)
add_library(dtrrt::navigator ALIAS dtrrt_navigator)
target_include_directories(dtrrt_navigator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dtrrt_navigator PRIVATE fmt::fmt dtrrt::warnings)

if(NOT TARGET dtrrt::transport OR NOT TARGET dtrrt::runtime)
  return()
endif()
find_package(spdlog REQUIRED)
add_executable(navigator src/main.cpp src/navigator_node.cpp src/navigator_params.cpp src/navigator_adapter.cpp)
target_link_libraries(navigator PRIVATE dtrrt::navigator dtrrt::runtime dtrrt::transport spdlog::spdlog
  dtrrt::warnings)
