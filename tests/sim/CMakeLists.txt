add_subdirectory(scenario)
add_subdirectory(render)
add_subdirectory(physics)
firetrack_add_test(sim_compensation_test SOURCES compensation_fit_test.cpp model_gap_test.cpp
                   LIBRARIES firetrack_app firetrack_scenario firetrack_sim)
firetrack_add_test(sim_devices_test SOURCES bench_devices_test.cpp sim_axis_test.cpp
                   sim_faults_test.cpp sim_water_test.cpp fire_test.cpp sim_body_test.cpp
                   water_marks_test.cpp frame_drops_test.cpp
                   LIBRARIES firetrack_sim firetrack_sim_physics)
# The fire's physics is tested through its own header (src/sim/physics);
# the renderer's tests' fixture is tests/sim/render's.
target_include_directories(sim_devices_test PRIVATE ${PROJECT_SOURCE_DIR}/src/sim
                                                   ${CMAKE_CURRENT_SOURCE_DIR})
# The world's true camera against the controller's chain.
firetrack_add_test(sim_true_camera_test SOURCES true_camera_test.cpp
                   LIBRARIES firetrack_sim_render firetrack_geometry)
