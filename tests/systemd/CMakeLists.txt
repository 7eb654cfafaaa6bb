# The unit passes systemd's own check, and `cmake --install` puts every
# file where the unit and the docs say.
# Registered whether or not systemd-analyze is here: where it is missing the
# tests fail and say so (tools/install-deps.sh installs it), rather than
# vanish from a green run.
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(NOT SYSTEMD_ANALYZE)
  set(SYSTEMD_ANALYZE systemd-analyze-not-found)
endif()
add_test(NAME systemd.unit_verifies
         COMMAND ${CMAKE_COMMAND} -DSYSTEMD_ANALYZE=${SYSTEMD_ANALYZE}
                 -DUNIT=${CMAKE_BINARY_DIR}/systemd/build-tree/firetrackd.service
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.cmake)
set_tests_properties(systemd.unit_verifies PROPERTIES LABELS unit)
add_test(NAME systemd.security_exposure_at_most_3
         COMMAND ${CMAKE_COMMAND} -DSYSTEMD_ANALYZE=${SYSTEMD_ANALYZE} -DMAX_EXPOSURE=3.0
                 -DUNIT=${CMAKE_BINARY_DIR}/systemd/build-tree/firetrackd.service
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/security_exposure.cmake)
set_tests_properties(systemd.security_exposure_at_most_3 PROPERTIES LABELS unit)
add_test(NAME install.puts_every_file_in_place
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSTAGE=${CMAKE_CURRENT_BINARY_DIR}/install-stage
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install.puts_every_file_in_place PROPERTIES LABELS unit)
# cmake --install needs every installed program built.
add_dependencies(sanitizer_pass firetrackd firetrack-sim firetrack-detect firetrack-calibrate)
