# End-to-end cases: the real node processes over real DDS on loopback, each case on its own domain.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(cases open obstacles narrow unknown_obstacle kill_planner mixed_fast_planner mixed_cyclone_planner bad_goals)
foreach(case ${cases})
  add_test(NAME integration.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cases.py ${case})
  set_tests_properties(integration.${case} PROPERTIES
    LABELS integration
    TIMEOUT 300
    ENVIRONMENT "DTRRT_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR};PYTHONDONTWRITEBYTECODE=1"
    # Alone: a node set and another test at once on two cores would starve the 100 Hz loop.
    RUN_SERIAL TRUE)
endforeach()
