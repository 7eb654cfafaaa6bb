# firetrack-load: the BMS server under load during a real-time incident
# (issue 8; docs/reliability.md). The full run (60 s twice, 32 clients) is
# tools/load-test.sh; ctest runs a short one, label load.
add_executable(firetrack-load load_driver.cpp phase_comparison.cpp)
target_link_libraries(firetrack-load PRIVATE firetrack_test_support firetrack_status_poller CLI11::CLI11
                                             nlohmann_json::nlohmann_json
                                             firetrack_warnings)
set_target_properties(firetrack-load PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(firetrack-load firetrackd)
# At the documented 10 %, as the full run: the loaded and unloaded phases
# interleave within each run and the same cycles are compared on both
# sides, so the machine's other work falls on both alike
# (docs/reliability.md#load gives the ratios measured without load). About
# 45 s. Run alone all the same: beside another test on two cores it failed
# once (2026-12-24, full suite -j2) and passed alone just after, since the
# other test's bursts do not fall on the loaded and unloaded phases alike.
add_test(NAME load.short_run_under_eight_pollers
         COMMAND firetrack-load --duration 20 --pollers 8 --rate-hz 50 --malformed 1
                 --half-open 1)
set_tests_properties(load.short_run_under_eight_pollers PROPERTIES LABELS load TIMEOUT 180
                                                                   RUN_SERIAL TRUE)

# The comparison itself, and the daemon's cycle trace it reads.
firetrack_add_test(load_phase_comparison_test
  SOURCES phase_comparison_test.cpp phase_comparison.cpp
  LIBRARIES firetrack_daemon)
