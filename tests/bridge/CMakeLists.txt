# The bridge: its protocol and conversions as unit tests (label bridge), and the real process driven by real
# Foxglove clients and a headless browser against a live node set (labels bridge;integration, domains 130-139).
include(GoogleTest)
if(NOT TARGET dtrrt::bridge_logic)
  return()
endif()
add_executable(test_bridge_logic unit/test_ws_protocol.cpp unit/test_foxglove_adapter.cpp)
target_link_libraries(test_bridge_logic PRIVATE dtrrt::bridge_logic dtrrt::warnings GTest::gtest_main)
gtest_discover_tests(test_bridge_logic PROPERTIES LABELS bridge DISCOVERY_TIMEOUT 30)

# End-to-end (cases.py): each case starts a node set, the bridge and a Node.js script of this folder; cases.py
# runs `npm ci` here first when node_modules is missing. The viewer case needs Debian's chromium.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(DTRRT_NODE node)
if(NOT DTRRT_NODE)
  # Not skipped in silence: the suite says what is missing (scripts/deps.sh installs it).
  message(WARNING "tests/bridge: no node on PATH; bridge.end_to_end will fail until nodejs is installed")
  add_test(NAME bridge.end_to_end COMMAND ${CMAKE_COMMAND} -E false)
  set_tests_properties(bridge.end_to_end PROPERTIES LABELS bridge)
  return()
endif()
foreach(case client_fastdds client_cyclonedds viewer bad_input slow_clients)
  add_test(NAME bridge.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cases.py ${case})
  set_tests_properties(bridge.${case} PROPERTIES
    LABELS "bridge;integration"
    TIMEOUT 400
    ENVIRONMENT "DTRRT_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR};PYTHONDONTWRITEBYTECODE=1"
    # A node set and a browser: load enough for one of the two cores, beside one other node set at most.
    PROCESSORS 1 RESOURCE_LOCK bridge_browser)
endforeach()
