# The systemd unit, configured with where firetrackd is installed; a second
# copy names the build folder's firetrackd, for the tests.
set(FIRETRACK_CONFIG_DIR /etc/firetrack)
set(FIRETRACK_DOC_DIR ${CMAKE_INSTALL_FULL_DOCDIR})
set(FIRETRACK_BIN_DIR ${CMAKE_INSTALL_FULL_BINDIR})
configure_file(firetrackd.service.in ${CMAKE_CURRENT_BINARY_DIR}/firetrackd.service @ONLY)
set(FIRETRACK_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
configure_file(firetrackd.service.in ${CMAKE_CURRENT_BINARY_DIR}/build-tree/firetrackd.service @ONLY)

install(FILES ${CMAKE_CURRENT_BINARY_DIR}/firetrackd.service
        DESTINATION lib/systemd/system)
install(FILES firetrack.sysusers DESTINATION lib/sysusers.d
        RENAME firetrack.conf)
