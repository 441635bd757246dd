# sim_node: the world and a base like a real one (cmd_vel in; odometry, tf, scan and the truth out).
if(NOT TARGET dtrrt::transport OR NOT TARGET dtrrt::runtime)
  return()
endif()
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)

# The logic, without DDS, so that tests can drive it directly.
add_library(dtrrt_sim_logic
  src/world.cpp
  src/base_model.cpp)
add_library(dtrrt::sim_logic ALIAS dtrrt_sim_logic)
target_include_directories(dtrrt_sim_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dtrrt_sim_logic PUBLIC dtrrt::core PRIVATE fmt::fmt dtrrt::warnings)

add_executable(sim_node
  src/main.cpp
  src/sim_node.cpp
  src/sim_params.cpp
  src/sim_adapter.cpp)
target_link_libraries(sim_node PRIVATE dtrrt::eval dtrrt::sim_logic dtrrt::runtime dtrrt::transport yaml-cpp
  dtrrt::atomic_file spdlog::spdlog CLI11::CLI11 dtrrt::warnings)
