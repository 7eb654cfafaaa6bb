# The supervisor state machine, scan planner and closed-loop aim: geometry,
# vision and hal interfaces only, no drivers, no simulator, no files.
add_library(firetrack_control STATIC
  aim_map.cpp
  jet_learning.cpp
  landing_by_change.cpp
  aim_tracker.cpp
  radius_rule.cpp
  spray_pattern.cpp
  control_config.cpp
  controller.cpp
  mission.cpp
  mission_light.cpp
  ground_down.cpp
  light_mode.cpp
  states/compensate_state.cpp
  states/fault_state.cpp
  states/idle_state.cpp
  states/locate_state.cpp
  states/maintenance_state.cpp
  states/scan_state.cpp
  states/soak_state.cpp
  states/spray_track_state.cpp
  states/test_shot_sequence.cpp
  states/verify_state.cpp
  frame_check.cpp
  debounced_input.cpp
  scan_planner.cpp
  state_machine.cpp
  supervisor_state.cpp
  test_shots.cpp
  transition_table.cpp
)
target_include_directories(firetrack_control PUBLIC ${PROJECT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firetrack_control PUBLIC firetrack_geometry firetrack_vision firetrack_config_keys
                                        PRIVATE firetrack_warnings)
