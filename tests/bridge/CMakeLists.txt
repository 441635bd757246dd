# The bridge: its protocol and conversions as unit tests (label bridge), and the real process driven by real
# Foxglove clients and a headless browser against a live node set (labels bridge;integration, domains 130-139).
include(GoogleTest)
if(NOT TARGET dtrrt::bridge_logic)
  return()
endif()
add_executable(test_bridge_logic unit/test_ws_protocol.cpp unit/test_foxglove_adapter.cpp)
target_link_libraries(test_bridge_logic PRIVATE dtrrt::bridge_logic dtrrt::warnings GTest::gtest_main)
gtest_discover_tests(test_bridge_logic PROPERTIES LABELS bridge DISCOVERY_TIMEOUT 30)
