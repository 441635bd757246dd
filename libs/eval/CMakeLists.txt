# dtrrt::eval: benchmark and evaluation helpers (lower bound, statistics, SVG, timed runs, tables/CSV).
# Pure C++ on top of dtrrt::core, no DDS; used by dtrrt_bench, the demo and integration tests.
add_library(dtrrt_eval
  src/lower_bound.cpp
  src/statistics.cpp
  src/svg.cpp
  src/run.cpp
  src/report.cpp
  src/robot_file.cpp
)
add_library(dtrrt::eval ALIAS dtrrt_eval)
target_include_directories(dtrrt_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dtrrt_eval PUBLIC dtrrt::core PRIVATE dtrrt::atomic_file dtrrt::warnings)
set_target_properties(dtrrt_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)
