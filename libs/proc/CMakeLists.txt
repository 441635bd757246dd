# dtrrt::proc: child processes for tests and benchmarks that start other processes (killed and reaped on
# destruction, PR_SET_PDEATHSIG as a backstop).
add_library(dtrrt_proc src/child_process.cpp)
add_library(dtrrt::proc ALIAS dtrrt_proc)
target_include_directories(dtrrt_proc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dtrrt_proc PRIVATE dtrrt::warnings)
