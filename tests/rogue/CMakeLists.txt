# A rogue publisher against a live node set (label rogue;integration, domains 150-159): malformed samples on
# every topic a node reads; each node names what was wrong, counts it in its status and carries on, and the
# robot stays within its limits and collision-free.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_executable(rogue_publisher ${CMAKE_CURRENT_SOURCE_DIR}/../tools/rogue_publisher.cpp)
dtrrt_flag_parsing_sources(${CMAKE_CURRENT_SOURCE_DIR}/../tools/rogue_publisher.cpp)
target_link_libraries(rogue_publisher PRIVATE dtrrt::transport dtrrt::runtime dtrrt::warnings)
foreach(vendor fastdds cyclonedds)
  add_test(NAME rogue.${vendor} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cases.py ${vendor})
  set_tests_properties(rogue.${vendor} PROPERTIES
    LABELS "rogue;integration"
    TIMEOUT 600
    ENVIRONMENT "DTRRT_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR};PYTHONDONTWRITEBYTECODE=1"
    # The longest cases (about 100 s): started early, so that they do not end the run alone.
    PROCESSORS 1 COST 500)
endforeach()
