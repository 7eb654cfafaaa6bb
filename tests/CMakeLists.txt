include(GoogleTest)

# What the default sanitizer pass runs (tools/asan-ci.sh): the tests
# labelled unit or fuzz and the representative hil subset (label
# hil_subset, tests/hil/CMakeLists.txt). This target builds only their
# executables and the programs those run, not every test. It leaves out the
# tests labelled incident (besides unit): each runs whole incidents or test
# shots through a started firetrackd, 20 to 80 s under the sanitizers; of
# those it keeps Daemon.RunsAWholeIncidentAndStopsWhenItEnds
# (docs/reliability.md#ci).
add_custom_target(sanitizer_pass)

# FIRETRACK_SOURCE_DIR and FIRETRACK_BINARY_DIR for every test, named on one
# small file's command line only (support/source_paths.hpp says why).
add_library(firetrack_test_paths STATIC ${PROJECT_SOURCE_DIR}/tests/support/source_paths.cpp)
target_compile_definitions(firetrack_test_paths PRIVATE
  FIRETRACK_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
  FIRETRACK_BINARY_DIR_PATH="${CMAKE_BINARY_DIR}")
target_link_libraries(firetrack_test_paths PRIVATE firetrack_warnings)

# firetrack_add_test(NAME SOURCES a.cpp b.cpp LIBRARIES lib... [LABELS label...] [TIMEOUT s])
# One GoogleTest executable; every test case becomes its own CTest test,
# killed after TIMEOUT seconds (300 unless given).
function(firetrack_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gmock GTest::gtest_main
                                        firetrack_test_paths firetrack_warnings)
  target_compile_options(${name} PRIVATE -include ${PROJECT_SOURCE_DIR}/tests/support/source_paths.hpp)
  # Unit tests unless labelled otherwise (hil runs whole incidents).
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}" TIMEOUT ${ARG_TIMEOUT})
  if("unit" IN_LIST labels)
    add_dependencies(sanitizer_pass ${name})
  endif()
endfunction()

# firetrack_label_tests(TARGET TESTS name... LABELS label...): these tests of
# TARGET (a firetrack_add_test) get these labels besides the target's own
# (ctest adds labels, it never takes one away). gtest_discover_tests finds the
# tests only when the executable is built, so the labels are set when ctest
# reads the tests, after gtest's own lists (as for hil_subset,
# tests/hil/CMakeLists.txt). A name the built executable does not hold stops
# ctest with an error, so that a renamed test cannot drop its label unseen.
function(firetrack_label_tests target)
  cmake_parse_arguments(ARG "" "" "TESTS;LABELS" ${ARGN})
  set(label_names "${ARG_TESTS}")
  set(label_labels "${ARG_LABELS}")
  set(label_list "${target}_TESTS")
  file(RELATIVE_PATH label_caller ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_LIST_FILE})
  set(include_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(CONFIGURE OUTPUT ${include_file} CONTENT [==[
# Written by firetrack_label_tests (tests/CMakeLists.txt) for @target@.
if(@label_list@)
  foreach(test IN ITEMS @label_names@)
    # No IN_LIST: ctest reads this file with no policies set.
    list(FIND @label_list@ "${test}" found_at)
    if(found_at EQUAL -1)
      message(FATAL_ERROR "@label_caller@: firetrack_label_tests names ${test}, which @target@ does not hold")
    endif()
    set_tests_properties("${test}" PROPERTIES LABELS "@label_labels@")
  endforeach()
endif()
]==] @ONLY)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
endfunction()

# Linked into every test program that drives the supervisor: a test during
# which a controller refused a transition fails (tests/support).
add_library(firetrack_no_illegal_transitions OBJECT
            ${PROJECT_SOURCE_DIR}/tests/support/no_illegal_transitions.cpp)
target_link_libraries(firetrack_no_illegal_transitions PUBLIC firetrack_control GTest::gtest
                      PRIVATE firetrack_warnings)

# The tests' own hal::Clocks (tests/support/test_clocks.hpp), header only.
add_library(firetrack_test_clocks INTERFACE)
target_include_directories(firetrack_test_clocks INTERFACE ${PROJECT_SOURCE_DIR}/tests/support
                                                           ${PROJECT_SOURCE_DIR}/include)

add_subdirectory(common)
add_subdirectory(config)
add_subdirectory(geometry)
add_subdirectory(app)
add_subdirectory(vision)
add_subdirectory(control)
add_subdirectory(hil)
add_subdirectory(sim)
add_subdirectory(drivers)
add_subdirectory(tools)
add_subdirectory(campaign)
add_subdirectory(synthetic)
add_subdirectory(format)
add_subdirectory(systemd)
add_subdirectory(package)
add_subdirectory(load)
add_subdirectory(soak)
add_subdirectory(fuzz)
add_subdirectory(ci)
add_subdirectory(bench)
add_subdirectory(docs)
