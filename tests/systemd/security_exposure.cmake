# systemd-analyze security on the installed unit: the overall exposure must
# be at most MAX_EXPOSURE (issue 8: 3.0). Offline, so that no running
# systemd is needed; the figure is printed for the reliability notes.
if(SYSTEMD_ANALYZE STREQUAL "systemd-analyze-not-found")
  message(FATAL_ERROR "systemd-analyze is not installed, so the unit cannot be checked: "
                      "tools/install-deps.sh installs it (Debian package systemd)")
endif()
execute_process(COMMAND ${SYSTEMD_ANALYZE} security --offline=yes ${UNIT}
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
string(REGEX MATCH "Overall exposure level for firetrackd.service: ([0-9]+\\.[0-9])" matched
             "${output}${errors}")
if(NOT matched)
  message(FATAL_ERROR "systemd-analyze security ${UNIT} (exit ${result}) gave no exposure:\n"
                      "${output}${errors}")
endif()
set(exposure "${CMAKE_MATCH_1}")
message(STATUS "firetrackd.service exposure ${exposure} (at most ${MAX_EXPOSURE})")
if(exposure GREATER MAX_EXPOSURE)
  message(FATAL_ERROR "firetrackd.service exposure ${exposure} is above ${MAX_EXPOSURE}:\n${output}")
endif()
