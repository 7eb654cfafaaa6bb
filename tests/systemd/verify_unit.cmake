# systemd-analyze verify: exit status 0 and nothing said about the unit.
if(SYSTEMD_ANALYZE STREQUAL "systemd-analyze-not-found")
  message(FATAL_ERROR "systemd-analyze is not installed, so the unit cannot be checked: "
                      "tools/install-deps.sh installs it (Debian package systemd)")
endif()
execute_process(COMMAND ${SYSTEMD_ANALYZE} verify ${UNIT}
                RESULT_VARIABLE result ERROR_VARIABLE errors OUTPUT_VARIABLE output)
string(FIND "${errors}${output}" "firetrackd.service" mentioned)
if(NOT result EQUAL 0 OR NOT mentioned EQUAL -1)
  message(FATAL_ERROR "systemd-analyze verify ${UNIT} (exit ${result}):\n${output}${errors}")
endif()
