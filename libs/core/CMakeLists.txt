# dtrrt::core: the DT-RRT planning core and the RRT baseline. Pure C++ + Eigen, no DDS.
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(nanoflann REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(dtrrt_core
  src/occupancy_grid.cpp
  src/map_loader.cpp
  src/png_loader.cpp
  src/distance_field.cpp
  src/params.cpp
  src/scenario.cpp
  src/dynamics.cpp
  src/edge.cpp
  src/workspace_index.cpp
  src/planner_common.cpp
  src/dtrrt.cpp
  src/dtrrt_sampling.cpp
  src/dtrrt_tree.cpp
  src/dtrrt_replan.cpp
  src/dtrrt_refine.cpp
  src/rrt.cpp
)
add_library(dtrrt::core ALIAS dtrrt_core)
target_include_directories(dtrrt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dtrrt_core
  PUBLIC dtrrt::base Eigen3::Eigen
  PRIVATE dtrrt::warnings yaml-cpp PNG::PNG nanoflann::nanoflann)
set_target_properties(dtrrt_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
