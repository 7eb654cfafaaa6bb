add_library(firetrack_test_support STATIC ${PROJECT_SOURCE_DIR}/tests/support/run_process.cpp
                                          ${PROJECT_SOURCE_DIR}/tests/support/child_process.cpp
                                          ${PROJECT_SOURCE_DIR}/tests/support/sim_daemon_config.cpp)
target_include_directories(firetrack_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(firetrack_test_support PRIVATE FIRETRACK_BINARY_DIR="${CMAKE_BINARY_DIR}"
                                                          FIRETRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(firetrack_test_support PRIVATE firetrack_warnings)
# The BMS client of firetrack-load and firetrack-soak.
add_library(firetrack_status_poller STATIC ${PROJECT_SOURCE_DIR}/tests/support/status_poller.cpp)
target_include_directories(firetrack_status_poller PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(firetrack_status_poller PUBLIC PkgConfig::MODBUS PRIVATE firetrack_warnings)

firetrack_add_test(firetrack_tool_tests SOURCES calibrate_cli_test.cpp
                   LIBRARIES firetrack_test_support nlohmann_json::nlohmann_json)
# The tests run the tools, so the tools must be built first.
add_dependencies(firetrack_tool_tests firetrack-calibrate)

firetrack_add_test(firetrack_detect_tool_tests SOURCES detect_cli_test.cpp
                   LIBRARIES firetrack_test_support firetrack_synthetic opencv_imgcodecs opencv_videoio
                             nlohmann_json::nlohmann_json)
add_dependencies(firetrack_detect_tool_tests firetrack-detect)

firetrack_add_test(firetrack_sim_tool_tests SOURCES sim_cli_test.cpp
                   LIBRARIES firetrack_test_support opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(firetrack_sim_tool_tests firetrack-sim)

firetrack_add_test(firetrackd_tool_tests SOURCES firetrackd_cli_test.cpp
                   LIBRARIES firetrack_test_support firetrack_records firetrack_app
                             nlohmann_json::nlohmann_json PkgConfig::MODBUS)
add_dependencies(firetrackd_tool_tests firetrackd firetrack-calibrate)
# Whole incidents or test-shot series through firetrackd (label incident,
# tests/CMakeLists.txt); the shorter stops, kills and refusals stay unit.
firetrack_label_tests(
  firetrackd_tool_tests
  TESTS Firetrackd.TestShotsWriteAShotsFileThatFitCompensationReads
        Firetrackd.AnAimMapNotSavedAtStopExitsFour Firetrackd.ABmsClientWatchesAWholeIncident
        Firetrackd.TheBmsStartsTestShotsAndResetsTheAimMap
  LABELS incident)

# --check-config on the machine's side: files, folders, ports, unit slips.
firetrack_add_test(firetrackd_check_config_tests SOURCES check_config_test.cpp
                   LIBRARIES firetrack_test_support)
add_dependencies(firetrackd_check_config_tests firetrackd)

firetrack_add_test(firetrack_shots_tool_tests SOURCES shots_cli_test.cpp
                   LIBRARIES firetrack_test_support nlohmann_json::nlohmann_json)
add_dependencies(firetrack_shots_tool_tests firetrack-calibrate)

firetrack_add_test(firetrack_install_tool_tests SOURCES install_cli_test.cpp
                   LIBRARIES firetrack_test_support firetrack_app nlohmann_json::nlohmann_json
                             tomlplusplus::tomlplusplus)
add_dependencies(firetrack_install_tool_tests firetrack-calibrate)

firetrack_add_test(firetrack_intrinsics_tool_tests SOURCES intrinsics_cli_test.cpp
                   LIBRARIES firetrack_test_support firetrack_synthetic_chessboard opencv_imgcodecs
                             firetrack_app
                             nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
add_dependencies(firetrack_intrinsics_tool_tests firetrack-calibrate)

# The live view in headless Chromium (Debian's chromium and chromium-driver),
# driven through chromedriver's W3C WebDriver API; skipped where they are
# not installed. It leaves its screenshot in this build folder.
firetrack_add_test(firetrack_liveview_browser_tests SOURCES liveview_browser_test.cpp
                   LIBRARIES firetrack_test_support PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
                   LABELS browser unit)
target_compile_definitions(firetrack_liveview_browser_tests PRIVATE
                           LIVEVIEW_BROWSER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(firetrack_liveview_browser_tests firetrackd)

firetrack_add_test(firetrack_aim_map_tool_tests SOURCES aim_map_cli_test.cpp
                   LIBRARIES firetrack_test_support firetrack_app nlohmann_json::nlohmann_json)
add_dependencies(firetrack_aim_map_tool_tests firetrack-calibrate)

# SIGKILL at random moments (issue 8): label durability, minutes long.
firetrack_add_test(firetrack_durability_tests SOURCES durability_test.cpp
                   LIBRARIES firetrack_test_support firetrack_app firetrack_records
                             nlohmann_json::nlohmann_json
                   LABELS durability)
add_dependencies(firetrack_durability_tests firetrackd)

# tools/demo.sh's daemon step on a fresh clone: no warning, the aim map kept.
firetrack_add_test(firetrack_demo_tests SOURCES demo_daemon_test.cpp
                   LIBRARIES firetrack_test_support nlohmann_json::nlohmann_json LABELS incident)
add_dependencies(firetrack_demo_tests firetrackd)

# firetrack-detect evaluate on a small drawn set (label evaluate: about 20 s of
# CPU, kept out of the sanitizer pass).
firetrack_add_test(firetrack_detect_evaluate_tests SOURCES detect_evaluate_test.cpp
                   LIBRARIES firetrack_test_support nlohmann_json::nlohmann_json
                   LABELS evaluate TIMEOUT 600)
add_dependencies(firetrack_detect_evaluate_tests firetrack-detect)
