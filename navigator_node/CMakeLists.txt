# navigator_node: Nav2's NavigateToPose and NavigateThroughPoses actions in front of the planner, library
# dtrrt::navigator (the goals' rules and the navigation logic, without DDS).
add_library(dtrrt_navigator src/goal_table.cpp)
add_library(dtrrt::navigator ALIAS dtrrt_navigator)
target_include_directories(dtrrt_navigator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dtrrt_navigator PRIVATE dtrrt::warnings)
