firetrack_add_test(control_transition_table_test SOURCES transition_table_test.cpp
                   LIBRARIES firetrack_control)
firetrack_add_test(control_parts_test SOURCES control_parts_test.cpp LIBRARIES firetrack_control)
firetrack_add_test(control_launch_aim_loop_test SOURCES launch_aim_loop_test.cpp
                   LIBRARIES firetrack_control)
firetrack_add_test(control_safety_test SOURCES controller_safety_test.cpp
                   LIBRARIES firetrack_control firetrack_app firetrack_no_illegal_transitions)
firetrack_add_test(control_aim_map_test SOURCES aim_map_test.cpp
                   LIBRARIES firetrack_control firetrack_app firetrack_no_illegal_transitions)
firetrack_add_test(control_jet_learning_test SOURCES jet_learning_test.cpp
                   LIBRARIES firetrack_control)
firetrack_add_test(control_transition_log_test SOURCES transition_log_test.cpp
                   LIBRARIES firetrack_control)
firetrack_add_test(control_states_test SOURCES states_test.cpp
                   LIBRARIES firetrack_control firetrack_app)
firetrack_add_test(control_spray_pattern_test SOURCES spray_pattern_test.cpp
                   LIBRARIES firetrack_control)
firetrack_add_test(control_landing_by_change_test SOURCES landing_by_change_test.cpp
                   LIBRARIES firetrack_control)
firetrack_add_test(control_light_mode_test SOURCES light_mode_test.cpp
                   LIBRARIES firetrack_control)
