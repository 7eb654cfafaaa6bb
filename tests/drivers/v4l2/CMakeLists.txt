# The V4L2 camera against a fake device that speaks the ioctl protocol, and
# once against a real /dev/video node where there is one.
add_library(firetrack_v4l2_fake STATIC fake_v4l2_device.cpp test_card.cpp)
target_include_directories(firetrack_v4l2_fake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firetrack_v4l2_fake PUBLIC firetrack_driver_v4l2 opencv_core opencv_imgcodecs
                                          PRIVATE firetrack_warnings)

firetrack_add_test(drivers_v4l2_tests
  SOURCES v4l2_config_test.cpp v4l2_open_test.cpp v4l2_capture_test.cpp v4l2_conversion_test.cpp
          v4l2_controls_test.cpp v4l2_unplug_test.cpp frame_converter_test.cpp
  LIBRARIES firetrack_v4l2_fake firetrack_driver_v4l2 firetrack_config firetrack_test_clocks)
# frame_converter_test.cpp tests the driver's own converter header.
target_include_directories(drivers_v4l2_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/drivers/v4l2)

firetrack_add_test(drivers_v4l2_hardware_tests
  SOURCES v4l2_hardware_test.cpp
  LIBRARIES firetrack_driver_v4l2
  LABELS hardware)
