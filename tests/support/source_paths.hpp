#pragma once
// Where a test finds the source tree and the build folder. Every test
// executable is compiled with this header forced in (tests/CMakeLists.txt)
// and links the one small file that holds the two paths
// (source_paths.cpp), so that no other file's command line names them: a
// clone elsewhere of the same sources then finds its objects in ccache.

namespace firetrack::testing_support {

const char* source_dir();
const char* binary_dir();

}  // namespace firetrack::testing_support

#define FIRETRACK_SOURCE_DIR (::firetrack::testing_support::source_dir())
#define FIRETRACK_BINARY_DIR (::firetrack::testing_support::binary_dir())
