include(GoogleTest)

# What the default sanitizer pass runs (tools/asan-ci.sh): the tests
# labelled unit or fuzz and the representative hil subset (label
# hil_subset, tests/hil/CMakeLists.txt). This target builds only their
# executables and the programs those run, not every test.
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
