# Unit and statistical tests of dtrrt::core (ctest label "core").
add_executable(dtrrt_core_tests
  tree_check.cpp
  test_maps.cpp
  test_controllers.cpp
  test_edges.cpp
  test_dtrrt.cpp
  test_rrt.cpp
  test_scenarios.cpp
)
target_link_libraries(dtrrt_core_tests PRIVATE dtrrt::core dtrrt::warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(dtrrt_core_tests PRIVATE DTRRT_SCENARIO_DIR="${DTRRT_SHARED_DIR}/scenarios")
include(GoogleTest)
gtest_discover_tests(dtrrt_core_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

# The whole-file writer of libs/base, here with the other unit tests of what the planning core stands on.
add_executable(test_atomic_file test_atomic_file.cpp)
target_link_libraries(test_atomic_file PRIVATE dtrrt::atomic_file dtrrt::warnings GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_atomic_file PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
