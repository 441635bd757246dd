find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)

# The launcher's logic as a library, so that the unit tests can reach it without spawning it.
add_library(dtrrt_launch_lib STATIC
  node_set.cpp
  substitute.cpp
  fleet.cpp
  launch_plan.cpp
  child_process.cpp
  output.cpp
  supervisor.cpp)
add_library(dtrrt::launch ALIAS dtrrt_launch_lib)
target_include_directories(dtrrt_launch_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dtrrt_launch_lib PUBLIC dtrrt::base yaml-cpp spdlog::spdlog PRIVATE dtrrt::warnings)

add_executable(dtrrt_launch main.cpp)
dtrrt_flag_parsing_sources(main.cpp)
target_link_libraries(dtrrt_launch PRIVATE dtrrt::launch CLI11::CLI11 dtrrt::warnings)
