# Camera intrinsics from chessboard photos (firetrack-calibrate intrinsics).
add_library(firetrack_calibration_intrinsics STATIC intrinsics.cpp intrinsics_files.cpp photo_check.cpp)
target_include_directories(firetrack_calibration_intrinsics PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_calibration_intrinsics PUBLIC opencv_core
                      PRIVATE firetrack_common opencv_imgproc opencv_imgcodecs opencv_calib3d firetrack_warnings)
