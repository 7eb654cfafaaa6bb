# Whole incidents through the simulator: label hil (not unit). Each links
# the check that fails a test during which a transition was refused.
firetrack_add_test(hil_test SOURCES hil_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
firetrack_add_test(hil_test_shots_test SOURCES test_shots_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
# The documented commissioning procedure on worlds unlike the model: test
# shots, fit-compensation's fit, then the first shots of incidents.
firetrack_add_test(hil_commissioning_test SOURCES commissioning_test.cpp
                   LIBRARIES firetrack_harness firetrack_calibration_shots firetrack_daemon
                             firetrack_no_illegal_transitions LABELS hil)
# A controller whose jet model is wrong: the world's water is not the model's.
firetrack_add_test(hil_wrong_model_test SOURCES wrong_model_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
# The landing by change against the water-off reference, where the single
# image cannot tell the splash from the ground under it.
firetrack_add_test(hil_landing_reference_test SOURCES landing_reference_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
# An area fire wider than the splash: the sweep wets it whole ([control.sweep]).
firetrack_add_test(hil_area_fire_test SOURCES area_fire_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
# Frames the camera loses: gaps the controller copes with, a stall beyond them.
firetrack_add_test(hil_dropped_frames_test SOURCES dropped_frames_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
# Night: the IR illuminator, and flame-only tracking without one.
firetrack_add_test(hil_night_test SOURCES night_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
# The fault matrix: every fault kind in every state, one test per cell
# (docs/fault-matrix.md); a full disk under the daemon.
firetrack_add_test(hil_fault_matrix_test
                   SOURCES fault_matrix_test.cpp fault_matrix_run.cpp fault_matrix_cells.cpp
                           fault_edges_test.cpp fault_matrix_water_not_stopped_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions firetrack_daemon
                             firetrack_bms app_records_test_support
                   LABELS hil)

# The representative hil subset, label hil_subset (as well as hil): what the
# default sanitizer pass runs of the 275 hil tests (tools/asan-ci.sh,
# docs/reliability.md#ci); tools/test.sh --full runs them all. Why it is
# enough: the fault matrix cells below strike every fault kind of the matrix
# (the sixteen of the simulated world, each output's failure its own, and the
# full disk) once, and their places
# are every supervisor state (idle, scan, locate, compensate, spray_track,
# soak, verify, maintenance, fault) plus the test shots; together they show
# every reaction of docs/fault-matrix.md (a fault, a jam seen only at the
# next move, nothing, the test shots aborted, a second fault in fault) and,
# with keep_water and stop_and_disable, every safe state. Every fault reason
# of the supervisor is struck but no_water_flow, which the matrix does not
# strike: HilFault.NoWaterAtAll... is here for it. The paper's (45, 45)
# incident is the whole job without a fault, as the demo runs it.
# hil_subset_test (below, label unit) checks that the tests this selects hold
# every fault kind, state and fault reason, so that the subset cannot rot.
set(hil_subset_cells
    camera_stall_in_spray_track
    frames_corrupted_in_verify
    camera_failed_in_locate
    axis_comm_loss_in_compensate
    axis_fault_in_fault
    filter_stuck_in_scan
    flow_lost_in_soak
    estop_in_idle
    output_failed_in_maintenance
    output_failed_pump_in_spray_track
    output_failed_fire_confirmed_relay_in_soak
    output_failed_spraying_relay_in_compensate
    output_failed_fault_relay_in_idle
    valve_stuck_in_verify
    valve_stuck_energised_in_scan
    alarm_chatter_in_test_shots
    disk_full_in_spray_track
    camera_stall_in_spray_track_keep_water
    axis_fault_in_spray_track_stop_and_disable)
list(JOIN hil_subset_cells "|" hil_subset_alternatives)
# ctest's names are "Hil/FaultMatrix.Cell/<cell>  # GetParam() = <cell>".
set(hil_subset_regex
    "^Hil/FaultMatrix\\.Cell/(${hil_subset_alternatives})( |$)|^HilFault\\.NoWaterAtAll|^Hil/PaperLayout\\.FoundAimedAndExtinguished/\"paper_45_45\\.toml\"$")
# The tests are found when their executable is built (gtest_discover_tests),
# so the label is set when ctest reads them, after gtest's own lists.
set(hil_subset_labels ${CMAKE_CURRENT_BINARY_DIR}/hil_subset_labels.cmake)
file(CONFIGURE OUTPUT ${hil_subset_labels} CONTENT [==[
# Written by tests/hil/CMakeLists.txt: the label hil_subset on the hil tests
# that the subset's regular expression selects.
foreach(test IN LISTS hil_test_TESTS hil_test_shots_test_TESTS hil_fault_matrix_test_TESTS)
  if(test MATCHES [=[@hil_subset_regex@]=])
    set_tests_properties("${test}" PROPERTIES LABELS "hil;hil_subset")
  endif()
endforeach()
]==] @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${hil_subset_labels})
# The executables that hold the subset's tests.
add_dependencies(sanitizer_pass hil_test hil_fault_matrix_test)

firetrack_add_test(hil_subset_test SOURCES hil_subset_test.cpp fault_matrix_cells.cpp
                   LIBRARIES firetrack_harness firetrack_test_support
                             nlohmann_json::nlohmann_json)
target_compile_definitions(hil_subset_test PRIVATE FIRETRACK_CTEST_COMMAND="${CMAKE_CTEST_COMMAND}")

# The hil tests judge the actuators by the world, never by ControllerStatus
# (judged_by_the_world.cmake): a scan of this folder's sources, and the
# scan's own test on a file of known reads, which it must find all of and
# nothing else.
add_test(NAME hil.judged_by_the_world
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/judged_by_the_world.cmake)
add_test(NAME hil.judged_by_the_world_finds_beliefs
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/judged_by_the_world_fixture
                 -DEXPECT_HITS=6 -P ${CMAKE_CURRENT_SOURCE_DIR}/judged_by_the_world.cmake)
set_tests_properties(hil.judged_by_the_world hil.judged_by_the_world_finds_beliefs
                     PROPERTIES LABELS unit)
