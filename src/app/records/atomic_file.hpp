#pragma once
// A whole file that readers see complete or not at all: written to a
// temporary name in the same folder, fsynced, renamed over the final name,
// and the folder fsynced so that the rename itself survives power loss.

#include <cstddef>
#include <filesystem>
#include <string>

#include "firetrack/app/records/record_files.hpp"

namespace firetrack::app::records::detail {

struct FileFailure {
  int error = 0;          // errno value; 0 when the file was written
  std::string operation;  // what failed, with the path
};

FileFailure write_file_atomically(RecordFiles& files, const std::filesystem::path& path,
                                  const char* data, std::size_t size_bytes);

}  // namespace firetrack::app::records::detail
