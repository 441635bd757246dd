# The offboard/onboard split: two network namespaces joined by a veth pair (netns/), and the compose node
# sets in containers (containers/). ctest label `deploy`; they need root, as CI has.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(netns_cases split_fastdds_late_link split_cyclonedds_unicast link_cut loss_20 clock_ahead clock_behind clock_far_behind
  monitor_while_cut monitor_closer_while_cut monitor_off_collides)
foreach(case ${netns_cases})
  add_test(NAME deploy.netns.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/netns/cases.py ${case})
  set_tests_properties(deploy.netns.${case} PROPERTIES
    LABELS deploy
    TIMEOUT 300
    SKIP_RETURN_CODE 77
    ENVIRONMENT "DTRRT_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR};PYTHONDONTWRITEBYTECODE=1"
    # One deployment case at a time (namespaces, nft and containers change the host's network state), beside
    # at most one other node set.
    # COST: they run one after another, so they start first; a clean tree has no timings to order by.
    PROCESSORS 1 RESOURCE_LOCK deploy COST 1000)
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/containers/CMakeLists.txt)
  add_subdirectory(containers)
endif()
add_test(NAME deploy.no_engine COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/no_engine.py)
set_tests_properties(deploy.no_engine PROPERTIES LABELS deploy TIMEOUT 120
  ENVIRONMENT "DTRRT_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
