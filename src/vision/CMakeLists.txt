# Flame and water-jet detection: OpenCV only, no hardware, no robot state.
add_library(firetrack_vision binary_morphology.cpp flame_detector.cpp flame_tracker.cpp frame_quality.cpp grey_frames.cpp landing_checks.cpp landing_detector.cpp landing_line.cpp landing_path.cpp landing_region.cpp landing_ridge.cpp landing_ridge_jet.cpp landing_ridge_seeds.cpp landing_splash.cpp landing_trace.cpp landing_video.cpp landing_workspace.cpp water_off_reference.cpp)
target_include_directories(firetrack_vision PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_vision PUBLIC opencv_core opencv_imgproc PRIVATE firetrack_warnings)
