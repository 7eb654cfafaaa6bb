firetrack_add_test(firetrack_vision_tests
  SOURCES
    flame_detection_test.cpp
    flame_base_detection_test.cpp
    landing_detection_test.cpp
    landing_far_jet_test.cpp
    flame_tracker_test.cpp
    frame_quality_test.cpp
    landing_video_test.cpp
    water_off_reference_test.cpp
  LIBRARIES firetrack_vision firetrack_synthetic opencv_videoio opencv_calib3d
)

# Its own binary: it replaces the global operator new to count allocations.
# Not under the sanitizers, which replace operator new themselves.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  firetrack_add_test(firetrack_vision_allocation_tests
    SOURCES steady_state_allocation_test.cpp
    LIBRARIES firetrack_vision firetrack_synthetic
  )
endif()

# The real images (../shared/real-images: outside the repository, README.md
# there names sources and licences). Labelled real; each case is skipped,
# saying why, where the folder is absent.
set(FIRETRACK_REAL_IMAGES_DIR "${PROJECT_SOURCE_DIR}/../shared/real-images"
    CACHE PATH "the real-image set (labels.json, README.md) the real-labelled tests read")
firetrack_add_test(firetrack_vision_real_images_tests
  SOURCES real_images_test.cpp
  LIBRARIES firetrack_vision opencv_imgcodecs nlohmann_json::nlohmann_json
  LABELS real
)
# Named on this one file's command line only (source_paths.hpp says why).
set_source_files_properties(real_images_test.cpp PROPERTIES
  COMPILE_DEFINITIONS "FIRETRACK_REAL_IMAGES_DIR=\"${FIRETRACK_REAL_IMAGES_DIR}\"")
