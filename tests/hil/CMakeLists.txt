# Whole incidents through the simulator: label hil (not unit).
firetrack_add_test(hil_test SOURCES hil_test.cpp LIBRARIES firetrack_sim_incident LABELS hil)
firetrack_add_test(hil_test_shots_test SOURCES test_shots_test.cpp LIBRARIES firetrack_sim_incident
                   LABELS hil)
