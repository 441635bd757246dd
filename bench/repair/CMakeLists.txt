# repair_bench: patch -> valid trajectory on the core (issue 12 item 3). The node-level figure is the planner
# node's own (map_update_to_trajectory in its summary), driven by node_repair_bench.py.
find_package(CLI11 REQUIRED)
dtrrt_flag_parsing_sources(repair_bench.cpp)  # its hot loops are the core's
add_executable(repair_bench repair_bench.cpp)
target_link_libraries(repair_bench PRIVATE dtrrt::core dtrrt::eval CLI11::CLI11 dtrrt::warnings)
