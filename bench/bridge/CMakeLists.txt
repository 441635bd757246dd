# The bridge benchmark's DDS side (bridge_bench.py runs it with the bridge and WebSocket clients).
if(TARGET dtrrt::transport AND TARGET dtrrt::runtime)
  add_executable(bridge_bench_feed bridge_feed.cpp)
  target_link_libraries(bridge_bench_feed PRIVATE dtrrt::transport dtrrt::runtime dtrrt::warnings)
endif()
