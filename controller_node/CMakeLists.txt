# controller_node: the robot's onboard controller (trajectory in, cmd_vel out), library dtrrt::controller.
if(NOT TARGET dtrrt::transport OR NOT TARGET dtrrt::runtime)
  return()
endif()
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# The logic, without DDS: the node and the in-process loop (closed_loop/) drive it alike.
add_library(dtrrt_controller
  src/clock_skew.cpp
  src/collision_monitor.cpp
  src/onboard_controller.cpp
  src/controller.cpp)
add_library(dtrrt::controller ALIAS dtrrt_controller)
target_include_directories(dtrrt_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dtrrt_controller PUBLIC dtrrt::core PRIVATE fmt::fmt dtrrt::warnings)

# The one conversion point between wire and core types.
add_library(dtrrt_controller_adapter src/controller_adapter.cpp)
add_library(dtrrt::controller_adapter ALIAS dtrrt_controller_adapter)
target_link_libraries(dtrrt_controller_adapter PUBLIC dtrrt::controller dtrrt::runtime dtrrt::transport
  PRIVATE dtrrt::warnings)

add_executable(controller_node
  src/main.cpp
  src/controller_node.cpp
  src/controller_params.cpp)
target_link_libraries(controller_node PRIVATE dtrrt::controller_adapter dtrrt::controller dtrrt::eval
  dtrrt::runtime dtrrt::transport dtrrt::atomic_file spdlog::spdlog CLI11::CLI11 dtrrt::warnings)
