# Tests of dtrrt::eval and the dtrrt_bench command line (ctest label "eval").
add_executable(dtrrt_eval_tests
  test_lower_bound.cpp
  test_statistics.cpp
  test_svg.cpp
  test_report.cpp
  test_run.cpp
)
target_link_libraries(dtrrt_eval_tests PRIVATE dtrrt::eval dtrrt::core dtrrt::warnings GTest::gtest GTest::gtest_main)
# test_lower_bound.cpp plans the public scenarios.
target_compile_definitions(dtrrt_eval_tests PRIVATE DTRRT_SCENARIOS_DIR="${DTRRT_SHARED_DIR}/scenarios")
include(GoogleTest)
gtest_discover_tests(dtrrt_eval_tests PROPERTIES LABELS eval TIMEOUT 60 DISCOVERY_TIMEOUT 60)

if(TARGET dtrrt_bench)
  add_executable(dtrrt_bench_cli_tests test_bench_cli.cpp)
  target_link_libraries(dtrrt_bench_cli_tests PRIVATE dtrrt::warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(dtrrt_bench_cli_tests PRIVATE DTRRT_BENCH_EXE="$<TARGET_FILE:dtrrt_bench>")
  add_dependencies(dtrrt_bench_cli_tests dtrrt_bench)
  gtest_discover_tests(dtrrt_bench_cli_tests PROPERTIES LABELS eval TIMEOUT 120 DISCOVERY_TIMEOUT 60)
endif()

# The bench's own scenarios (build/scenarios) load, their goals are reachable, and DT-RRT solves each from
# three seeds within its time limit: the bench prints "0 of 3" over time for every one of the six.
if(TARGET dtrrt_bench AND DEFINED DTRRT_BENCH_SCENARIO_DIR)
  set(_own)
  foreach(name facing_away warehouse maze pillars zigzag long_aisles)
    list(APPEND _own ${DTRRT_BENCH_SCENARIO_DIR}/${name}.scenario.yaml)
  endforeach()
  add_test(NAME eval.bench_scenarios
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:dtrrt_bench> "-DFILES=${_own}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_scenarios_test.cmake)
  set_tests_properties(eval.bench_scenarios PROPERTIES LABELS eval TIMEOUT 180)
endif()
