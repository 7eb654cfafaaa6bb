# firetrack-load: the BMS server under load during a real-time incident
# (issue 8; docs/reliability.md). The full run (60 s twice, 32 clients) is
# tools/load-test.sh; ctest runs a short one, label load.
add_executable(firetrack-load load_driver.cpp)
target_link_libraries(firetrack-load PRIVATE firetrack_test_support firetrack_status_poller CLI11::CLI11
                                             nlohmann_json::nlohmann_json
                                             firetrack_warnings)
set_target_properties(firetrack-load PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(firetrack-load firetrackd)
# The short run's tolerance is 50 %, not the full run's 10 %: on this shared
# two-vCPU machine two runs of the same incident differ by more than 10 % in
# their CPU p99 with no load at all (docs/reliability.md#load gives the
# ratios measured), so 10 % here would fail on noise, not on the BMS.
add_test(NAME load.short_run_under_eight_pollers
         COMMAND firetrack-load --duration 20 --pollers 8 --rate-hz 50 --malformed 1
                 --half-open 1 --p99-tolerance 0.5)
set_tests_properties(load.short_run_under_eight_pollers PROPERTIES LABELS load TIMEOUT 180)
