# scale_bench: the core on a 100 m x 100 m, 2.5 cm map (issue 13). The repaired-trajectory time on that map is
# repair_bench's, run on site_100m.
find_package(CLI11 REQUIRED)
dtrrt_flag_parsing_sources(scale_bench.cpp)  # its hot loops are the core's
add_executable(scale_bench scale_bench.cpp)
target_link_libraries(scale_bench PRIVATE dtrrt::core dtrrt::eval CLI11::CLI11 dtrrt::warnings)
