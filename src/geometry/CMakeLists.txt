# Localisation, aiming and jet physics: Eigen only, no I/O, no time.
add_library(firetrack_geometry
  aim_correction.cpp
  aim_solver.cpp
  ballistics.cpp
  jet_fit.cpp
  camera_model.cpp
  compensation.cpp
  compensation_breakpoints.cpp
  kinematics.cpp
  flame_base.cpp
  install_calibration.cpp
  localisation.cpp
)
target_include_directories(firetrack_geometry PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_geometry PUBLIC Eigen3::Eigen PRIVATE firetrack_warnings)
