# The Modbus driver through its real seams: libmodbus over a pty pair (RTU)
# and over loopback TCP, against simulated drives served by libmodbus.
find_package(Threads REQUIRED)
add_library(firetrack_modbus_test_support STATIC
  drive_server.cpp
  drive_simulator.cpp
  pseudo_terminal.cpp
  test_configs.cpp)
target_link_libraries(firetrack_modbus_test_support
  PUBLIC firetrack_driver_modbus firetrack_test_clocks PkgConfig::MODBUS Threads::Threads
  PRIVATE firetrack_warnings)

firetrack_add_test(drivers_modbus_config_tests
  SOURCES modbus_config_test.cpp
  LIBRARIES firetrack_driver_modbus firetrack_config)

# The driver's inner parts (codec, health, errors) by their own headers.
firetrack_add_test(drivers_modbus_logic_tests
  SOURCES modbus_logic_test.cpp
  LIBRARIES firetrack_driver_modbus PkgConfig::MODBUS)
target_include_directories(drivers_modbus_logic_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/src/drivers/modbus)

firetrack_add_test(drivers_modbus_tcp_tests
  SOURCES modbus_tcp_test.cpp
  LIBRARIES firetrack_modbus_test_support)

firetrack_add_test(drivers_modbus_rtu_tests
  SOURCES modbus_rtu_test.cpp
  LIBRARIES firetrack_modbus_test_support)

firetrack_add_test(drivers_modbus_hardware_tests
  SOURCES modbus_hardware_test.cpp
  LIBRARIES firetrack_driver_modbus firetrack_config
  LABELS hardware)
