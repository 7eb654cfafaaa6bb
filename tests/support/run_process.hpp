#pragma once
// Runs one of the project's executables as a test would from a shell, and
// returns its exit status and both output streams.

#include <string>
#include <vector>

namespace firetrack::testing_support {

struct ProcessResult {
  int exit_status = -1;  // -1 where it did not exit normally
  std::string standard_output;
  std::string standard_error;
};

// argv[0] is a path; no shell is involved, so arguments need no quoting.
ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::string& standard_input = "");

// The path of an executable in the build folder's bin/.
std::string built_executable(const std::string& name);

}  // namespace firetrack::testing_support
