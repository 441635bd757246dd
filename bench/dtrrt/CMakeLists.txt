# dtrrt_bench: the paper's tables and pictures for any scenario files (DT-RRT and the RRT baseline).
find_package(CLI11 REQUIRED)
add_executable(dtrrt_bench
  main.cpp
  bench_options.cpp
  bench_scenario.cpp
)
target_link_libraries(dtrrt_bench PRIVATE dtrrt::eval dtrrt::core dtrrt::atomic_file CLI11::CLI11 dtrrt::warnings)
