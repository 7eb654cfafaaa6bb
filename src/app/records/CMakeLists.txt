# Durable incident records beside the control loop (docs/records.md): the
# control thread's calls only queue; two threads of the library's own
# write events.jsonl (group commit), snapshots and summary.json. File
# operations go through RecordFiles, so that tests can make them fail.
find_package(Threads REQUIRED)
add_library(firetrack_records STATIC
  annotate.cpp
  event_line.cpp
  event_reader.cpp
  event_writer.cpp
  incident_log.cpp
  posix_record_files.cpp
  record_names.cpp
  records_section.cpp
  snapshot_writer.cpp
  space_keeper.cpp
  status_board.cpp
  wakeup.cpp)
target_include_directories(firetrack_records PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_records
  PUBLIC firetrack_common firetrack_config nlohmann_json::nlohmann_json opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs spdlog::spdlog Threads::Threads firetrack_warnings)
