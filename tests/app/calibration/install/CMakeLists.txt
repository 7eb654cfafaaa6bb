# The installation's survey file and the refusals' words.
firetrack_add_test(calibration_install_test SOURCES install_test.cpp
                   LIBRARIES firetrack_calibration_install)
