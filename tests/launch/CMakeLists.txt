include(GoogleTest)

add_executable(launch_unit_test launch_unit_test.cpp)
target_link_libraries(launch_unit_test PRIVATE dtrrt::launch GTest::gmock GTest::gtest_main dtrrt::warnings)
gtest_discover_tests(launch_unit_test PROPERTIES LABELS launch TIMEOUT 30)

# Runs the real dtrrt_launch on small /bin/sh node sets; no DDS involved.
add_executable(launch_process_test launch_process_test.cpp launch_harness.cpp)
target_link_libraries(launch_process_test PRIVATE dtrrt::proc GTest::gmock GTest::gtest_main dtrrt::warnings)
target_compile_definitions(launch_process_test PRIVATE DTRRT_LAUNCH_EXE="$<TARGET_FILE:dtrrt_launch>"
                                                       DTRRT_LAUNCH_EXAMPLES="${PROJECT_SOURCE_DIR}/tools/launch/examples")
add_dependencies(launch_process_test dtrrt_launch)
gtest_discover_tests(launch_process_test PROPERTIES LABELS launch TIMEOUT 60)
