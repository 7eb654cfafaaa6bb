# Installs into a staging folder (DESTDIR) and checks that every file the
# unit and the docs name is there.
file(REMOVE_RECURSE ${STAGE})
execute_process(COMMAND ${CMAKE_COMMAND} -E env DESTDIR=${STAGE}
                        ${CMAKE_COMMAND} --install ${BUILD_DIR}
                RESULT_VARIABLE result OUTPUT_QUIET ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "cmake --install failed:\n${errors}")
endif()
foreach(path usr/bin/firetrackd usr/bin/firetrack-sim usr/lib/systemd/system/firetrackd.service
             usr/lib/sysusers.d/firetrack.conf etc/firetrack/firetrack.toml
             usr/share/doc/firetrack/hardware.md usr/lib/udev/rules.d/99-firetrack.rules)
  if(NOT EXISTS ${STAGE}/${path})
    message(FATAL_ERROR "cmake --install did not install /${path}")
  endif()
endforeach()
# The build's own prefix is /usr (the default this project sets).
file(READ ${STAGE}/usr/lib/systemd/system/firetrackd.service unit)
foreach(expected "ExecStart=/usr/bin/firetrackd --config /etc/firetrack/firetrack.toml" "Type=notify"
                 "WatchdogSec=")
  string(FIND "${unit}" "${expected}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "the installed unit lacks '${expected}'")
  endif()
endforeach()
