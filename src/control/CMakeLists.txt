# The supervisor state machine, scan planner and closed-loop aim: geometry,
# vision and hal interfaces only, no drivers, no simulator, no files.
add_library(firetrack_control STATIC
  aim_map.cpp
  aim_tracker.cpp
  control_config.cpp
  controller.cpp
  controller_search.cpp
  controller_spray.cpp
  controller_test_shots.cpp
  frame_check.cpp
  debounced_input.cpp
  scan_planner.cpp
  supervisor_state.cpp
  transition_table.cpp
)
target_include_directories(firetrack_control PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(firetrack_control PUBLIC firetrack_geometry firetrack_vision
                                        PRIVATE firetrack_warnings)
