firetrack_add_test(firetrack_app_tests SOURCES config_test.cpp LIBRARIES firetrack_app)
firetrack_add_test(app_config_keys_test SOURCES config_keys_test.cpp
                   LIBRARIES firetrack_app firetrack_scenario tomlplusplus::tomlplusplus)
firetrack_add_test(app_devices_test SOURCES devices_test.cpp
                   LIBRARIES firetrack_devices firetrack_control firetrack_v4l2_fake
                             drivers_gpio_test_support)
foreach(part bms records calibration liveview)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
firetrack_add_test(app_daemon_test SOURCES daemon_test.cpp LIBRARIES firetrack_daemon)
# Whole incidents, run again and again (label incident, tests/CMakeLists.txt).
firetrack_label_tests(
  app_daemon_test
  TESTS Daemon.RecordsTheIncidentsEventsSnapshotsAndSummary Daemon.KeepsTheLearnedAimMapAcrossRuns
        Daemon.AnAimMapThatCannotBeSavedIsCountedAndWarned
  LABELS incident)
