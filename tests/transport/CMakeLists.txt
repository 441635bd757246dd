# DDS tests with real processes: transport_tests (gtest) starts transport_peer processes and always stops them.
add_executable(transport_peer peer_main.cpp peer_scenarios.cpp ros2_scenarios.cpp service_scenarios.cpp
  graph_scenarios.cpp)
dtrrt_flag_parsing_sources(peer_main.cpp)
target_link_libraries(transport_peer PRIVATE dtrrt::transport dtrrt::warnings)

add_executable(transport_tests test_naming.cpp test_bounds.cpp test_processes.cpp test_fastdds_type_support.cpp)
target_link_libraries(transport_tests PRIVATE dtrrt::transport dtrrt::idl_fastdds dtrrt::proc GTest::gtest
  GTest::gtest_main dtrrt::warnings)
# test_fastdds_type_support.cpp tests the backend's private type support (libs/transport/src).
target_include_directories(transport_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/transport/src)
target_compile_definitions(transport_tests PRIVATE DTRRT_TRANSPORT_PEER="$<TARGET_FILE:transport_peer>")
add_dependencies(transport_tests transport_peer)

include(GoogleTest)
gtest_discover_tests(transport_tests PROPERTIES LABELS transport TIMEOUT 60 DISCOVERY_TIMEOUT 30)
# GCC 12 reports a false -Wstringop-overflow inside std::vector::resize of small structs (samples.hpp).
target_compile_options(transport_peer PRIVATE -Wno-stringop-overflow)
