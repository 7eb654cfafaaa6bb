#pragma once
// Writing a whole file so that a crash or a power cut leaves either the old
// contents or the new, never a mix: written in full under a temporary name
// beside it ("<name>.tmp"), fsynced, renamed over the final name, and the
// folder fsynced so that the rename itself survives. On a failure before
// the rename the old file is untouched and the temporary is removed (a full
// disk wants its space back).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "firetrack/common/file_calls.hpp"

namespace firetrack {

struct WriteFailure {
  int error = 0;          // the errno value
  std::string operation;  // the step and its path: "write /x/summary.json.tmp"
  // "write /x/summary.json.tmp: No space left on device (ENOSPC)"
  std::string message() const;
};

// nullopt where the file was written. Never throws for a failing disk;
// what failed is returned, so that a writer thread can count and retry.
std::optional<WriteFailure> write_file_durably(FileCalls& files, const std::filesystem::path& path,
                                               std::string_view data);

// The same on the POSIX calls, for callers that report by exception:
// throws std::runtime_error("cannot write /x/y.tmp: No space left on device
// (ENOSPC)").
void write_file_durably(const std::filesystem::path& path, std::string_view data);

}  // namespace firetrack
