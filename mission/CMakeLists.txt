# mission: the goal-sending client that the demo and the integration tests end with.
if(NOT TARGET dtrrt::transport OR NOT TARGET dtrrt::runtime OR NOT TARGET dtrrt::eval)
  return()
endif()
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
add_executable(mission
  src/main.cpp
  src/mission_node.cpp
  src/mission_params.cpp
  src/mission_adapter.cpp)
target_include_directories(mission PRIVATE src)
target_link_libraries(mission PRIVATE dtrrt::runtime dtrrt::transport dtrrt::eval dtrrt::core
  dtrrt::atomic_file spdlog::spdlog CLI11::CLI11 dtrrt::warnings)
