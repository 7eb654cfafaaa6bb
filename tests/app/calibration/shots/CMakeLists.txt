# The compensation fit from test shots: known slopes recovered, refusals
# named, the plot written.
firetrack_add_test(calibration_shots_test SOURCES shots_fit_test.cpp shots_file_test.cpp
                   LIBRARIES firetrack_calibration_shots opencv_core opencv_imgcodecs)
