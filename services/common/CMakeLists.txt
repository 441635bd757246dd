# Helpers shared by the service processes: parameters from YAML and flags, stop signals, logging, conversions.
if(TARGET dtrrt::transport)
  find_package(yaml-cpp REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(CLI11 REQUIRED)
  add_library(dtrrt_services_common
    src/grid_msgs.cpp
    src/node_runtime.cpp
    src/param_binder.cpp)
  add_library(dtrrt::services_common ALIAS dtrrt_services_common)
  target_include_directories(dtrrt_services_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(dtrrt_services_common PUBLIC dtrrt::core dtrrt::transport yaml-cpp spdlog::spdlog CLI11::CLI11
    PRIVATE dtrrt::warnings)
endif()
