// Replays fuzz inputs without libFuzzer: every file of the folders (or the
// files) named on the command line goes once through the target's
// LLVMFuzzerTestOneInput, in name order. Built in every configuration, GCC
// included, so that the seed corpora and the crashers kept in
// tests/fuzz/regressions run as ordinary tests. A folder that does not
// exist is reported and skipped (a target that never crashed has no
// regressions folder); no input at all is a failure.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_named(int argc, char** argv) {
  std::vector<fs::path> inputs;
  for (int index = 1; index < argc; ++index) {
    const fs::path path = argv[index];
    std::error_code error;
    if (fs::is_directory(path, error)) {
      for (const auto& entry : fs::recursive_directory_iterator(path)) {
        if (entry.is_regular_file()) inputs.push_back(entry.path());
      }
    } else if (fs::is_regular_file(path, error)) {
      inputs.push_back(path);
    } else {
      std::cout << "replay: " << path.string() << ": not there, skipped\n";
    }
  }
  std::sort(inputs.begin(), inputs.end());
  return inputs;
}

std::vector<std::uint8_t> contents(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<fs::path> inputs = inputs_named(argc, argv);
  if (inputs.empty()) {
    std::cerr << "replay: no inputs (usage: " << argv[0] << " FOLDER_OR_FILE...)\n";
    return 1;
  }
  for (const fs::path& input : inputs) {
    const std::vector<std::uint8_t> bytes = contents(input);
    // Named before the call, so that a crash's output says which input.
    std::cout << "replay: " << input.string() << " (" << bytes.size() << " bytes)" << std::endl;
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
  }
  std::cout << "replay: " << inputs.size() << " inputs, none crashed\n";
  return 0;
}
