# Servo axes over Modbus (RTU over RS-485, or TCP) with libmodbus: one bus
# thread per line, the drive's register map from the configuration.
add_library(firetrack_driver_modbus
  axis_health.cpp
  axis_poller.cpp
  modbus_axis.cpp
  modbus_bus.cpp
  modbus_config.cpp
  modbus_section.cpp
  modbus_link.cpp
  register_codec.cpp)
target_include_directories(firetrack_driver_modbus PUBLIC ${PROJECT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(firetrack_driver_modbus
  PUBLIC firetrack_config
  PRIVATE PkgConfig::MODBUS spdlog::spdlog Threads::Threads firetrack_warnings)
