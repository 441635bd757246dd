# The planner node's logic, the onboard controller and the simulated base in one loop, without DDS.
if(NOT TARGET dtrrt::closed_loop)
  return()
endif()
add_executable(closed_loop_tests closed_loop_test.cpp goal_handling_test.cpp executive_phases_test.cpp)
target_link_libraries(closed_loop_tests PRIVATE dtrrt::closed_loop dtrrt::eval dtrrt::core
  GTest::gtest_main dtrrt::warnings)
target_compile_definitions(closed_loop_tests PRIVATE DTRRT_SCENARIOS_DIR="${DTRRT_SHARED_DIR}/scenarios")
add_executable(onboard_tests onboard_controller_test.cpp onboard_safety_test.cpp controller_test.cpp)
target_link_libraries(onboard_tests PRIVATE dtrrt::controller dtrrt::sim_logic dtrrt::core GTest::gtest_main
  dtrrt::warnings)
include(GoogleTest)
gtest_discover_tests(closed_loop_tests PROPERTIES LABELS "closed_loop" DISCOVERY_TIMEOUT 60)
gtest_discover_tests(onboard_tests PROPERTIES LABELS "closed_loop" DISCOVERY_TIMEOUT 60)
