# Commissioning: the installation's height, zero offsets and camera mount
# from surveyed markers (docs/commissioning-install.md).
add_library(firetrack_calibration_install STATIC install_observations.cpp install_messages.cpp)
target_link_libraries(firetrack_calibration_install PUBLIC firetrack_geometry firetrack_config
                      PRIVATE firetrack_warnings)
target_include_directories(firetrack_calibration_install PUBLIC ${PROJECT_SOURCE_DIR}/include)
