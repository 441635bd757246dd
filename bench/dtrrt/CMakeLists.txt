# dtrrt_bench: the paper's tables and pictures for any scenario files (DT-RRT and the RRT baseline).
find_package(CLI11 REQUIRED)
add_executable(dtrrt_bench
  main.cpp
  bench_options.cpp
  bench_scenario.cpp
)
target_link_libraries(dtrrt_bench PRIVATE dtrrt::eval dtrrt::core dtrrt::atomic_file CLI11::CLI11 dtrrt::warnings)

# The bench's own scenarios (bench/scenarios/make_scenarios.py) next to the public three: build outputs in
# build/scenarios/, so that benchmarks and tests read them in place like ../shared/scenarios.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(DTRRT_BENCH_SCENARIO_DIR ${CMAKE_BINARY_DIR}/scenarios CACHE INTERNAL "")
set(_scenario_outputs)
foreach(name facing_away warehouse maze pillars zigzag long_aisles large/site_100m large/site_20m)
  list(APPEND _scenario_outputs ${DTRRT_BENCH_SCENARIO_DIR}/${name}.scenario.yaml
       ${DTRRT_BENCH_SCENARIO_DIR}/${name}.map.yaml ${DTRRT_BENCH_SCENARIO_DIR}/${name}.pgm)
endforeach()
add_custom_command(
  OUTPUT ${_scenario_outputs}
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/scenarios/make_scenarios.py ${DTRRT_BENCH_SCENARIO_DIR}
  DEPENDS ${PROJECT_SOURCE_DIR}/bench/scenarios/make_scenarios.py
  COMMENT "Drawing the bench's scenarios in ${DTRRT_BENCH_SCENARIO_DIR}")
add_custom_target(dtrrt_bench_scenarios ALL DEPENDS ${_scenario_outputs})
