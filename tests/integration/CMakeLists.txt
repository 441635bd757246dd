# End-to-end cases: the real node processes over real DDS on loopback, each case on its own domain.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_executable(ros2_probe ${CMAKE_CURRENT_SOURCE_DIR}/../tools/ros2_probe.cpp)
dtrrt_flag_parsing_sources(${CMAKE_CURRENT_SOURCE_DIR}/../tools/ros2_probe.cpp)
target_link_libraries(ros2_probe PRIVATE dtrrt::transport dtrrt::runtime dtrrt::warnings)
# A ROS 2-style action client of the navigator (issue 21), written from the ROS 2 definitions alone.
add_executable(action_client ${CMAKE_CURRENT_SOURCE_DIR}/../tools/action_client.cpp)
dtrrt_flag_parsing_sources(${CMAKE_CURRENT_SOURCE_DIR}/../tools/action_client.cpp)
target_link_libraries(action_client PRIVATE dtrrt::transport dtrrt::runtime dtrrt::warnings)
set(cases open obstacles narrow unknown_obstacle kill_planner mixed_fast_planner mixed_cyclone_planner bad_goals
  kill_controller cmd_vel_twist_fastdds cmd_vel_stamped_cyclonedds planner_says_why ros2_robot_node_set
  navigate_to_pose navigate_cancel_and_waypoints navigate_unreachable)
# The defects seen from outside (issue 7), each on both vendors.
foreach(vendor fastdds cyclonedds)
  list(APPEND cases rviz_goal_${vendor} zero_quaternion_${vendor} refused_goal_keeps_${vendor}
    two_planners_${vendor} odom_jump_${vendor} tf_${vendor} planner_failover_${vendor})
endforeach()
# The 100 m site (issue 13): 16 M cells through mapping, DDS and the planner; domains 152-153.
list(APPEND cases big_map_fastdds big_map_cyclonedds)
foreach(case ${cases})
  add_test(NAME integration.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cases.py ${case})
  set_tests_properties(integration.${case} PROPERTIES
    LABELS integration
    TIMEOUT 300
    ENVIRONMENT "DTRRT_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR};DTRRT_BENCH_SCENARIO_DIR=${DTRRT_BENCH_SCENARIO_DIR};PYTHONDONTWRITEBYTECODE=1"
    # Two node sets at once at most (ctest -j 2): a third on two cores would starve the 100 Hz loops.
    PROCESSORS 1)
endforeach()
# The 95 m drive alone takes about two minutes.
set_tests_properties(integration.big_map_fastdds integration.big_map_cyclonedds PROPERTIES TIMEOUT 420)

