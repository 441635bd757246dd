# The node framework every process uses: the one main (runNodeMain), parameters from YAML and flags, stop
# signals, logging, and the conversions and input checks all nodes share.
if(TARGET dtrrt::transport)
  find_package(yaml-cpp REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(CLI11 REQUIRED)
  add_library(dtrrt_runtime
    src/frame_msgs.cpp
    src/grid_msgs.cpp
    src/node_main.cpp
    src/node_runtime.cpp
    src/param_binder.cpp
    src/refusal_counter.cpp)
  add_library(dtrrt::runtime ALIAS dtrrt_runtime)
  dtrrt_flag_parsing_sources(src/node_main.cpp src/param_binder.cpp)
  target_include_directories(dtrrt_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(dtrrt_runtime PUBLIC dtrrt::core dtrrt::transport yaml-cpp spdlog::spdlog CLI11::CLI11
    PRIVATE dtrrt::warnings)
endif()
