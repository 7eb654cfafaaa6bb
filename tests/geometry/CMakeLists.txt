# The geometry library's unit tests. OpenCV is linked here only, to
# cross-check the lens model against cv::projectPoints and cv::undistortPoints.
firetrack_add_test(firetrack_geometry_tests
  SOURCES
    aim_correction_test.cpp
    aim_solver_test.cpp
    angles_test.cpp
    ballistics_test.cpp
    camera_model_test.cpp
    compensation_test.cpp
    compensation_breakpoints_test.cpp
    flame_base_test.cpp
    jet_fit_test.cpp
    kinematics_test.cpp
    localisation_failure_test.cpp
    localisation_test.cpp
    paper_localisation_test.cpp
    paper_test_points_test.cpp
  LIBRARIES firetrack_geometry opencv_core opencv_calib3d
)

# Installation calibration (firetrack-calibrate install): fits simulated
# sightings, so it runs on its own and quickly.
firetrack_add_test(firetrack_install_calibration_tests
  SOURCES install_calibration_test.cpp
  LIBRARIES firetrack_geometry
)
