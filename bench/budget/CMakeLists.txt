# budget_bench: travel time against the planner node's per-cycle growth budget (issue 12 item 4).
if(NOT TARGET dtrrt::closed_loop)
  return()
endif()
find_package(CLI11 REQUIRED)
dtrrt_flag_parsing_sources(budget_bench.cpp)  # its hot loops are the core's
add_executable(budget_bench budget_bench.cpp)
target_link_libraries(budget_bench PRIVATE dtrrt::closed_loop dtrrt::eval dtrrt::core
  CLI11::CLI11 dtrrt::warnings)
