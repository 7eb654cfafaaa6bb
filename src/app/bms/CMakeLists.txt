# The Modbus TCP status server for the building management system: its own
# thread beside the control loop, fed by a lock-free snapshot and handing
# commands back through atomics.
find_package(Threads REQUIRED)
add_library(firetrack_bms STATIC
  bms_commands.cpp
  bms_section.cpp
  bms_server.cpp
  frame_buffer.cpp
  ipv4_network.cpp
  register_map.cpp
  request_policy.cpp
  server_loop.cpp
  snapshot_fill.cpp
  status_snapshot.cpp)
target_include_directories(firetrack_bms PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_bms
  PUBLIC firetrack_config firetrack_control
  PRIVATE PkgConfig::MODBUS spdlog::spdlog Threads::Threads firetrack_warnings)
