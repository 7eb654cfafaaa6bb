# firetrack_add_test takes the target's name first, positionally.
firetrack_add_test(sim_scenario_test SOURCES scenario_test.cpp scenario_writer_test.cpp LIBRARIES firetrack_scenario)
