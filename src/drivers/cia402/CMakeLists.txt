# CiA 402 servo axes over SocketCAN: CANopen (NMT, SDO, PDO, heartbeat,
# EMCY) and the drive profile's power state machine behind hal::Axis.
find_package(Threads REQUIRED)

add_library(firetrack_driver_cia402 STATIC
  axis_bus.cpp
  axis_bus_frames.cpp
  can_transport.cpp
  canopen_frames.cpp
  cia402_axis.cpp
  cia402_config.cpp
  cia402_section.cpp
  drive_setup.cpp
  emergency_codes.cpp
  power_state.cpp
  profile_position.cpp
  sdo_abort_codes.cpp
  sdo_client.cpp
  socketcan.cpp)
target_include_directories(firetrack_driver_cia402 PUBLIC ${PROJECT_SOURCE_DIR}/include
                                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firetrack_driver_cia402 PUBLIC firetrack_config Threads::Threads
                                              PRIVATE firetrack_common spdlog::spdlog firetrack_warnings)
