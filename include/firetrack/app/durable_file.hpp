#pragma once
// Writing a small file so that a crash or a power cut leaves either the old
// contents or the new, never a mix: a temporary name in the same folder,
// fsynced, renamed over the final name, and the folder fsynced so that the
// rename itself survives. For the aim map and the test-shot files (the
// incident records have their own, behind an interface that tests can fail).

#include <filesystem>
#include <string_view>

namespace firetrack::app {

// Throws std::runtime_error naming the step, the path and the system's
// reason ("cannot create /x/y.tmp: No space left on device").
void write_file_durably(const std::filesystem::path& path, std::string_view data);

}  // namespace firetrack::app
