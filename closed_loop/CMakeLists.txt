# The executive, the onboard controller and the simulated base in one loop on simulated time (no DDS), for
# the closed-loop tests and the budget benchmark.
if(NOT TARGET dtrrt::planner_logic OR NOT TARGET dtrrt::controller OR NOT TARGET dtrrt::sim_logic)
  return()
endif()
add_library(dtrrt_closed_loop src/closed_loop.cpp)
add_library(dtrrt::closed_loop ALIAS dtrrt_closed_loop)
target_include_directories(dtrrt_closed_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dtrrt_closed_loop PUBLIC dtrrt::planner_logic dtrrt::controller dtrrt::sim_logic
  PRIVATE dtrrt::warnings)
