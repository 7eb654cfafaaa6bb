# firetrack-soak: firetrackd through a simulated day (issue 8;
# docs/reliability.md). Not in ctest: a day takes the better part of an hour;
# tools/soak.sh runs it.
add_executable(firetrack-soak soak_driver.cpp)
target_link_libraries(firetrack-soak PRIVATE firetrack_common firetrack_test_support firetrack_status_poller CLI11::CLI11
                                             nlohmann_json::nlohmann_json
                                             firetrack_warnings)
set_target_properties(firetrack-soak PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(firetrack-soak firetrackd)
