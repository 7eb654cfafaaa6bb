# The incident records on a real file system in temporary folders, and on a
# fake RecordFiles that fails (ENOSPC, EIO, EROFS) or blocks on demand.
add_library(app_records_test_support STATIC fake_record_files.cpp)
target_include_directories(app_records_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(app_records_test_support PUBLIC firetrack_records PRIVATE firetrack_warnings)

firetrack_add_test(app_records_config_test SOURCES records_config_test.cpp
                   LIBRARIES firetrack_records firetrack_config)

firetrack_add_test(app_records_parts_test SOURCES parts_test.cpp
                   LIBRARIES firetrack_records app_records_test_support)
target_include_directories(app_records_parts_test PRIVATE ${PROJECT_SOURCE_DIR}/src/app/records)

firetrack_add_test(app_records_log_test
  SOURCES incident_log_test.cpp disk_errors_test.cpp rotation_test.cpp snapshot_test.cpp
  LIBRARIES firetrack_records app_records_test_support opencv_imgcodecs)

# A child process killed with SIGKILL mid-incident.
firetrack_add_test(app_records_kill_test SOURCES kill_durability_test.cpp
                   LIBRARIES firetrack_records app_records_test_support)
