# The Debian package (tools/package.sh, docs/packaging.md), built and checked
# as dpkg sees it, installed into a scratch root. Only in the release preset's
# build, the one tools/package.sh packages; label `package`. It fails, rather
# than skips, where dpkg or systemd-analyze is missing.
if(CMAKE_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build/release")
  add_test(NAME package.deb_checks_and_installs_in_scratch_root
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_VERSION} ${CMAKE_CURRENT_BINARY_DIR}/scratch)
  # Serial: tools/package.sh runs the build, which must not change programs
  # other tests are running.
  set_tests_properties(package.deb_checks_and_installs_in_scratch_root
                       PROPERTIES LABELS package RUN_SERIAL ON TIMEOUT 1800)
endif()
