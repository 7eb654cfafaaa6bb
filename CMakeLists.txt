cmake_minimum_required(VERSION 3.25)
project(firetrack VERSION 0.1.0 DESCRIPTION "Firefighting robot controller with video full closed loop" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable, tools and tests alike, lands in the build folder's bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(FIRETRACK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FIRETRACK_BUILD_BENCHMARKS "Build firetrack-bench (Google Benchmark)" ON)
# The libFuzzer executables beside the replay tests every build has
# (tests/fuzz, docs/fuzzing.md); the `fuzz` preset sets it with clang.
option(FIRETRACK_BUILD_FUZZERS "Build the libFuzzer fuzz targets (clang)" OFF)
if(FIRETRACK_BUILD_FUZZERS AND NOT (CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND FIRETRACK_BUILD_TESTS))
  message(FATAL_ERROR "firetrack: FIRETRACK_BUILD_FUZZERS needs clang's libFuzzer and the tests: "
                      "configure with the fuzz preset (cmake --preset fuzz)")
endif()

# A system service: /usr unless told otherwise, so that the unit's paths
# (configured now) are the installed ones.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()
include(GNUInstallDirs)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(FiretrackCcache)
include(FiretrackDependencies)
include(FiretrackWarnings)

add_subdirectory(src)
add_subdirectory(tools)

if(FIRETRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# What `cmake --install` puts on the controller, and so what the Debian
# package holds (packaging/): the programs, the systemd unit and its user,
# the udev rule (the GPIO chips' group as shipped; a copy in /etc/udev/rules.d
# takes its place for the camera and RS-485 names), the example configuration
# (to /etc/firetrack, whatever the prefix, where the unit looks for it), the
# docs and the site examples.
add_subdirectory(systemd)
install(TARGETS firetrackd firetrack-sim firetrack-detect firetrack-calibrate
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES config/udev/99-firetrack.rules DESTINATION lib/udev/rules.d)
install(FILES config/firetrack.toml DESTINATION /etc/firetrack)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES config/network/80-firetrack-can.network config/sim.toml
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
add_subdirectory(packaging)
