# Tests that read the docs (docs/doc-examples.md): every TOML example
# checked as its mark says, every register of docs/modbus.md read from a
# running BMS server, every command-line example run.
add_library(firetrack_markdown_examples STATIC markdown_examples.cpp)
target_link_libraries(firetrack_markdown_examples PRIVATE firetrack_warnings)

firetrack_add_test(docs_toml_examples_test SOURCES toml_examples_test.cpp
                   LIBRARIES firetrack_markdown_examples firetrack_test_support firetrack_scenario
                             firetrack_calibration_shots tomlplusplus::tomlplusplus
                   LABELS docs unit TIMEOUT 60)
add_dependencies(docs_toml_examples_test firetrackd)

firetrack_add_test(docs_modbus_map_test
                   SOURCES modbus_map_test.cpp ${PROJECT_SOURCE_DIR}/tests/app/bms/test_clients.cpp
                   LIBRARIES firetrack_markdown_examples firetrack_bms PkgConfig::MODBUS
                   LABELS docs unit TIMEOUT 60)
target_include_directories(docs_modbus_map_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/app/bms)

# Runs the programs (a campaign trial among them): label docs only, not unit.
firetrack_add_test(docs_cli_examples_test SOURCES cli_examples_test.cpp
                   LIBRARIES firetrack_markdown_examples firetrack_test_support
                   LABELS docs TIMEOUT 240)
add_dependencies(docs_cli_examples_test firetrackd firetrack-sim firetrack-detect firetrack-calibrate
                 firetrack-campaign)
# Not in the sanitizer and fuzz presets (FIRETRACK_BUILD_BENCHMARKS off).
if(TARGET firetrack-bench)
  add_dependencies(docs_cli_examples_test firetrack-bench)
endif()
