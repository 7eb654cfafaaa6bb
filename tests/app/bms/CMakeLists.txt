# The BMS Modbus server: its parts by themselves, then the server on
# loopback TCP against libmodbus clients and raw sockets.
firetrack_add_test(app_bms_unit_tests
  SOURCES snapshot_channel_test.cpp snapshot_fill_test.cpp bms_commands_test.cpp
          bms_config_test.cpp request_policy_test.cpp frame_buffer_test.cpp
  LIBRARIES firetrack_bms firetrack_config PkgConfig::MODBUS)
target_include_directories(app_bms_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/app/bms)

firetrack_add_test(app_bms_server_tests
  SOURCES bms_server_test.cpp test_clients.cpp
  LIBRARIES firetrack_bms PkgConfig::MODBUS)
