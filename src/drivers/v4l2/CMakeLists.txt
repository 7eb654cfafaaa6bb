# The V4L2 camera behind hal::Camera. The system calls go through
# V4l2Syscalls, so that the tests run the same code against a fake device.
add_library(firetrack_driver_v4l2
  fourcc.cpp
  frame_converter.cpp
  real_v4l2_syscalls.cpp
  v4l2_camera.cpp
  v4l2_camera_config.cpp
  v4l2_camera_section.cpp
  v4l2_session.cpp)
target_include_directories(firetrack_driver_v4l2 PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_driver_v4l2
  PUBLIC firetrack_config
  PRIVATE firetrack_common opencv_core opencv_imgproc opencv_imgcodecs spdlog::spdlog firetrack_warnings)
