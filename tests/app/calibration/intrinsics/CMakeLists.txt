# Synthetic chessboard photos of known truth, also for the CLI test.
add_library(firetrack_synthetic_chessboard STATIC synthetic_chessboard.cpp)
target_include_directories(firetrack_synthetic_chessboard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firetrack_synthetic_chessboard PUBLIC firetrack_calibration_intrinsics opencv_core
                      PRIVATE opencv_imgproc opencv_calib3d firetrack_warnings)

firetrack_add_test(firetrack_calibration_intrinsics_tests SOURCES intrinsics_test.cpp
                   LIBRARIES firetrack_calibration_intrinsics firetrack_synthetic_chessboard
                             opencv_imgproc opencv_imgcodecs tomlplusplus::tomlplusplus)
