# The CiA 402 driver against a simulated drive on the far end of a
# socketpair; the `hardware` test runs both on vcan0 where it exists.
add_library(drivers_cia402_sim_drive STATIC sim_drive.cpp sim_sdo_server.cpp)
target_include_directories(drivers_cia402_sim_drive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(drivers_cia402_sim_drive PUBLIC firetrack_driver_cia402
                                               PRIVATE firetrack_warnings)

firetrack_add_test(drivers_cia402_test
  SOURCES canopen_test.cpp can_transport_test.cpp sdo_client_test.cpp profile_position_test.cpp
          cia402_config_test.cpp cia402_axis_test.cpp cia402_axis_fault_test.cpp
  LIBRARIES drivers_cia402_sim_drive firetrack_driver_cia402 firetrack_config firetrack_test_clocks)

firetrack_add_test(drivers_cia402_hardware_test
  SOURCES vcan_test.cpp
  LIBRARIES drivers_cia402_sim_drive firetrack_driver_cia402
  LABELS hardware)
