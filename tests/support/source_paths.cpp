// The paths behind source_paths.hpp, from this file's command line alone.

namespace firetrack::testing_support {

const char* source_dir() { return FIRETRACK_SOURCE_DIR_PATH; }
const char* binary_dir() { return FIRETRACK_BINARY_DIR_PATH; }

}  // namespace firetrack::testing_support
