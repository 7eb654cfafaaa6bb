# The Debian package (CPack DEB): what `cmake --install` installs, as
# firetrack_<version>_amd64.deb; tools/package.sh builds it, docs/packaging.md
# says how to use it. Depends comes from dpkg-shlibdeps on the programs, so it
# names the Debian 12 runtime packages they link.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME firetrack)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
# Wrapped for the control file; CPack indents each line.
string(JOIN "\n" CPACK_PACKAGE_DESCRIPTION
       "firetrackd, run by systemd, controls a two-joint water monitor with a camera:"
       "it finds a ground fire in the infrared image, aims the water at it and keeps"
       "it there by watching where the jet lands. firetrack-sim, firetrack-detect and"
       "firetrack-calibrate simulate incidents, run the detectors offline and"
       "commission an installation."
       ""
       "Installing enables nothing: edit /etc/firetrack/firetrack.toml, then enable"
       "firetrackd.service.")
set(FIRETRACK_PACKAGE_MAINTAINER "firetrack maintainers <maintainers@firetrack.invalid>"
    CACHE STRING "The Debian package's Maintainer field")
set(CPACK_PACKAGE_CONTACT "${FIRETRACK_PACKAGE_MAINTAINER}")
# The unit names the programs by the configured prefix: the package puts them there.
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The service user comes from systemd-sysusers where systemd is installed;
# the tools run without it.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS systemd)
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
# conffiles: the configuration under /etc survives upgrades with the
# integrator's edits and goes only on purge. The scripts: the user on
# installation, nothing enabled or started (deb/postinst says why).
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_SOURCE_DIR}/deb/conffiles ${CMAKE_CURRENT_SOURCE_DIR}/deb/postinst
    ${CMAKE_CURRENT_SOURCE_DIR}/deb/prerm ${CMAKE_CURRENT_SOURCE_DIR}/deb/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

include(CPack)
