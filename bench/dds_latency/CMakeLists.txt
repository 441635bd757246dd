# dds_latency_bench: ping-pong between two processes per vendor pair, plus a raw UDP baseline (the demo).
add_executable(dds_latency_bench main.cpp dds_roles.cpp late_map_roles.cpp udp_roles.cpp stats.cpp report.cpp)
target_link_libraries(dds_latency_bench PRIVATE dtrrt::transport dtrrt::proc dtrrt::atomic_file dtrrt::warnings)
