# A fleet in one world (issue 13 item 4): deploy/fleet.yaml with four robots; domain 156.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME fleet.four_robots COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.py)
set_tests_properties(fleet.four_robots PROPERTIES
  LABELS "fleet;integration"
  TIMEOUT 300
  ENVIRONMENT "DTRRT_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PYTHONDONTWRITEBYTECODE=1"
  # Twenty processes: it takes both cores, so nothing runs beside it.
  PROCESSORS 2 RUN_SERIAL TRUE)
