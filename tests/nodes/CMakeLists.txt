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

add_executable(test_navigator_logic test_goal_table.cpp test_navigation.cpp)
target_link_libraries(test_navigator_logic PRIVATE dtrrt::navigator dtrrt::warnings GTest::gtest_main)
gtest_discover_tests(test_navigator_logic PROPERTIES LABELS nodes DISCOVERY_TIMEOUT 30)

# Multi-process DDS tests: the real node binaries, started and stopped by the test, each file on its own domain.
if(TARGET localization)
  add_executable(test_localization_replay test_localization_replay.cpp)
  target_link_libraries(test_localization_replay PRIVATE dtrrt::localization_node dtrrt::transport dtrrt::proc
    dtrrt::warnings GTest::gtest_main)
  target_compile_definitions(test_localization_replay PRIVATE DTRRT_LOCALIZATION_BIN="$<TARGET_FILE:localization>")
  add_dependencies(test_localization_replay localization)
  # One ctest per test case would run them in parallel on the same domain; keep the file as one test.
  add_test(NAME localization_replay COMMAND test_localization_replay)
  set_tests_properties(localization_replay PROPERTIES LABELS "nodes;integration" TIMEOUT 180)

  # kill -9 while recording: the log keeps every pose up to the kill, replay reports the torn tail.
  add_executable(test_localization_kill test_localization_kill.cpp)
  target_link_libraries(test_localization_kill PRIVATE dtrrt::localization_node dtrrt::transport dtrrt::proc
    dtrrt::warnings GTest::gtest_main)
  target_compile_definitions(test_localization_kill PRIVATE DTRRT_LOCALIZATION_BIN="$<TARGET_FILE:localization>")
  add_dependencies(test_localization_kill localization)
  add_test(NAME localization_kill COMMAND test_localization_kill)
  set_tests_properties(localization_kill PROPERTIES LABELS "nodes;integration" TIMEOUT 120)
endif()

if(TARGET mapping)
  add_executable(test_mapping_node test_mapping_node.cpp)
  target_link_libraries(test_mapping_node PRIVATE dtrrt::runtime dtrrt::transport dtrrt::proc dtrrt::warnings
    GTest::gtest_main)
  target_compile_definitions(test_mapping_node PRIVATE DTRRT_MAPPING_BIN="$<TARGET_FILE:mapping>")
  add_dependencies(test_mapping_node mapping)
  add_test(NAME mapping_node COMMAND test_mapping_node)
  set_tests_properties(mapping_node PROPERTIES LABELS "nodes;integration" TIMEOUT 180)
endif()

if(TARGET dtrrt::mapping_node AND TARGET dtrrt::localization_node)
  add_executable(test_service_params test_params.cpp)
  target_link_libraries(test_service_params PRIVATE dtrrt::mapping_node dtrrt::localization_node dtrrt::warnings
    GTest::gtest_main)
  target_compile_definitions(test_service_params PRIVATE
    DTRRT_MAPPING_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/../../services/mapping/config/mapping.yaml"
    DTRRT_LOCALIZATION_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/../../services/localization/config/localization.yaml")
  gtest_discover_tests(test_service_params PROPERTIES LABELS nodes DISCOVERY_TIMEOUT 30)
endif()

# What the nodes refuse before it reaches the planner or the wheels: bad orientations, jumps, foreign writers.
if(TARGET dtrrt::planner_adapter AND TARGET dtrrt::controller)
  add_executable(test_input_checks test_input_checks.cpp test_refusal_counter.cpp)
  target_link_libraries(test_input_checks PRIVATE dtrrt::planner_adapter dtrrt::controller dtrrt::warnings
    GTest::gtest_main)
  gtest_discover_tests(test_input_checks PROPERTIES LABELS nodes DISCOVERY_TIMEOUT 30)
endif()

# Every node's start-up: parameters in force logged, bad input refused with exit code 2 (no DDS traffic).
if(TARGET planner_node AND TARGET sim_node AND TARGET mission AND TARGET mapping AND TARGET localization)
  add_executable(test_node_startup test_node_startup.cpp)
  target_link_libraries(test_node_startup PRIVATE dtrrt::proc dtrrt::warnings GTest::gtest_main)
  target_compile_definitions(test_node_startup PRIVATE
    DTRRT_PLANNER_BIN="$<TARGET_FILE:planner_node>" DTRRT_SIM_BIN="$<TARGET_FILE:sim_node>"
    DTRRT_MISSION_BIN="$<TARGET_FILE:mission>" DTRRT_MAPPING_BIN="$<TARGET_FILE:mapping>"
    DTRRT_LOCALIZATION_BIN="$<TARGET_FILE:localization>"
    DTRRT_SCENARIOS_DIR="${DTRRT_SHARED_DIR}/scenarios")
  add_dependencies(test_node_startup planner_node sim_node mission mapping localization)
  gtest_discover_tests(test_node_startup PROPERTIES LABELS nodes DISCOVERY_TIMEOUT 30)
endif()
