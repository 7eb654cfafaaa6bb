# Commissioning: the eq 9 compensation fitted to test shots (docs/commissioning.md).
add_library(firetrack_calibration_shots STATIC shots_reader.cpp shots_fit.cpp shots_coverage.cpp
                                                shots_plot.cpp)
target_link_libraries(firetrack_calibration_shots PUBLIC firetrack_app firetrack_config
                      PRIVATE opencv_core opencv_imgproc opencv_imgcodecs firetrack_warnings)
