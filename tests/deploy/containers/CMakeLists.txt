# The compose node sets in real containers (podman-compose). Each case builds its own image from build/bin, runs
# its own compose project on its own DDS domain (120..127), and removes all of it. Exit 77 = skipped (no podman);
# with DTRRT_REQUIRE_CONTAINERS=1 in the environment a missing podman fails instead.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(cases demo split_fastdds split_cyclonedds split_fastdds_unicast split_cyclonedds_unicast
  kill_planner kill_mapping kill_localization)
foreach(case ${cases})
  add_test(NAME deploy.containers.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cases.py ${case})
  set_tests_properties(deploy.containers.${case} PROPERTIES
    LABELS deploy
    TIMEOUT 300
    SKIP_RETURN_CODE 77
    ENVIRONMENT "DTRRT_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR};DTRRT_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    # One deployment case at a time (see ../CMakeLists.txt), beside at most one other node set: that one is on
    # loopback, so the external interface's packet counters still see only this run.
    PROCESSORS 1 RESOURCE_LOCK deploy COST 1000)
endforeach()
