# The synthetic frame generator's own tests: determinism, the truth it
# reports, and the physics the detectors rely on.
firetrack_add_test(firetrack_synthetic_tests
  SOURCES
    imaging_test.cpp
    flame_physics_test.cpp
    ir_frame_test.cpp
    visible_frame_test.cpp
  LIBRARIES firetrack_synthetic opencv_core opencv_imgproc
)
