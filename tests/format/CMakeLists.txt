# The code is formatted with the root .clang-format; this test fails on any
# file that clang-format would change.
find_program(CLANG_FORMAT clang-format)
if(NOT CLANG_FORMAT)
  message(FATAL_ERROR "firetrack: clang-format was not found. Install the Debian package 'clang-format'.")
endif()
file(GLOB_RECURSE firetrack_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.hpp
  ${PROJECT_SOURCE_DIR}/include/*.hpp
  ${PROJECT_SOURCE_DIR}/tools/*.cpp ${PROJECT_SOURCE_DIR}/tools/*.hpp
  ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.hpp)
add_test(NAME format.clang_format COMMAND ${CLANG_FORMAT} --dry-run --Werror ${firetrack_sources})
set_tests_properties(format.clang_format PROPERTIES LABELS "format")
