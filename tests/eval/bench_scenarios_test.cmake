# eval.bench_scenarios: runs dtrrt_bench --first on the bench's own scenarios and fails unless it exits 0
# (every file loaded, every goal reachable) and every scenario was solved by all three seeds in time.
execute_process(COMMAND ${BENCH} --planner dtrrt --first --seeds 3 --clock cpu --no-progress ${FILES}
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE code)
message("${out}")
if(NOT code EQUAL 0)
  message(FATAL_ERROR "dtrrt_bench exited ${code}: ${err}")
endif()
string(REGEX MATCHALL "plan time \\(s\\)[^\n]*" rows "${out}")
list(LENGTH FILES expected)
list(LENGTH rows found)
if(NOT found EQUAL expected)
  message(FATAL_ERROR "expected ${expected} plan-time rows, found ${found}")
endif()
foreach(row IN LISTS rows)
  if(NOT row MATCHES " 0 of 3$")
    message(FATAL_ERROR "a scenario was not solved by every seed in time: ${row}")
  endif()
endforeach()
