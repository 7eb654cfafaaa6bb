# Whole incidents through the simulator: label hil (not unit). Each links
# the check that fails a test during which a transition was refused.
firetrack_add_test(hil_test SOURCES hil_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
firetrack_add_test(hil_test_shots_test SOURCES test_shots_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions LABELS hil)
# The fault matrix: every fault kind in every state, one test per cell
# (docs/fault-matrix.md); a full disk under the daemon.
firetrack_add_test(hil_fault_matrix_test
                   SOURCES fault_matrix_test.cpp fault_matrix_run.cpp fault_matrix_cells.cpp
                           fault_edges_test.cpp
                   LIBRARIES firetrack_harness firetrack_no_illegal_transitions firetrack_daemon
                             app_records_test_support
                   LABELS hil)
