firetrack_add_test(firetrack_vision_tests
  SOURCES
    flame_detection_test.cpp
    landing_detection_test.cpp
    flame_tracker_test.cpp
    frame_quality_test.cpp
  LIBRARIES firetrack_vision firetrack_synthetic
)

# Its own binary: it replaces the global operator new to count allocations.
# Not under the sanitizers, which replace operator new themselves.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  firetrack_add_test(firetrack_vision_allocation_tests
    SOURCES steady_state_allocation_test.cpp
    LIBRARIES firetrack_vision firetrack_synthetic
  )
endif()
