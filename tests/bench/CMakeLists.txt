# The control cycle's budget on the release build (issue 20.5), measured by
# firetrack-bench (Google Benchmark, the thread's CPU time, so that other
# processes on a shared machine cannot fail it) and checked with generous
# bounds: in every repetition no cycle's own work longer than a frame
# (overruns 0) and the p99 within the frame period; the median of the
# repetitions' p50 within the documented 5 ms (docs/reliability.md,
# "Cycle-time budget"). Label bench; about 25 s.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND TARGET firetrack-bench)
  add_test(NAME bench.control_cycle_within_the_frame_period
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:firetrack-bench>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/control_cycle.json -DP50_BUDGET_MS=5.0
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_control_cycle.cmake)
  set_tests_properties(bench.control_cycle_within_the_frame_period
                       PROPERTIES LABELS bench TIMEOUT 300)
endif()
