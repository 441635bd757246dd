# Tests of the mapping and localization processes: pure logic (label nodes) and multi-process DDS tests
# (labels nodes;integration, domain ids 60-79).
include(GoogleTest)

add_executable(test_mapping_logic test_obstacle_layer.cpp test_ray_trace.cpp)
target_link_libraries(test_mapping_logic PRIVATE dtrrt::mapping_logic dtrrt::warnings GTest::gtest_main)
gtest_discover_tests(test_mapping_logic PROPERTIES LABELS nodes DISCOVERY_TIMEOUT 30)

add_executable(test_localization_logic test_pose_log.cpp test_pose_estimator.cpp)
target_link_libraries(test_localization_logic PRIVATE dtrrt::localization_logic dtrrt_pose_log_proto dtrrt::warnings
  GTest::gtest_main)
gtest_discover_tests(test_localization_logic PROPERTIES LABELS nodes DISCOVERY_TIMEOUT 30)
