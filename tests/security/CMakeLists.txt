# DDS Security (SECURITY.md): the real nodes with --secure on loopback, rogue participants that try to command the
# robot, bad security files, and the launcher's refusal of a mixed-vendor secure node set. Each case that talks
# DDS has its own domain (140-149) and makes its own PKI in a temporary directory.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_executable(secure_rogue secure_rogue.cpp)
dtrrt_flag_parsing_sources(secure_rogue.cpp)
target_link_libraries(secure_rogue PRIVATE dtrrt::transport dtrrt::runtime dtrrt::warnings)
set(cases pki bad_files mixed_refused pair_fastdds pair_cyclonedds trajectory_fastdds trajectory_cyclonedds
  goal_fastdds goal_cyclonedds demo_secure)
foreach(case ${cases})
  add_test(NAME security.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/security_cases.py ${case})
  set_tests_properties(security.${case} PROPERTIES
    LABELS security
    TIMEOUT 300
    ENVIRONMENT "DTRRT_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR};PYTHONDONTWRITEBYTECODE=1"
    # As the integration cases: one of the two node sets that may run at once.
    PROCESSORS 1)
endforeach()
