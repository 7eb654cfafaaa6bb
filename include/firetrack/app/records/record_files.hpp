#pragma once
// The few file operations the incident records make, behind an interface
// so that tests can make them fail (ENOSPC, EIO) or block on demand. Each
// returns 0 on success or the errno value of the failure; none throws.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "firetrack/common/file_calls.hpp"

namespace firetrack::app::records {

struct FolderUsage {
  std::string name;         // the folder's name inside the listed directory
  std::uint64_t bytes = 0;  // every regular file in it, recursively
};

// The calls of a durable whole-file write (summary.json, snapshots) come
// from FileCalls; these are the ones the event log and the space keeper add.
class RecordFiles : public FileCalls {
 public:
  // mkdir -p: an existing directory is success.
  virtual int make_directories(const std::filesystem::path& path) = 0;
  // O_WRONLY | O_APPEND | O_CREAT; `size_bytes` is the file's size once open.
  virtual int open_append(const std::filesystem::path& path, int& fd,
                          std::uint64_t& size_bytes) = 0;
  // Whether the open file still has a name (its folder was not removed).
  virtual int linked(int fd, bool& is_linked) = 0;
  // The sub-folders of `directory` with their sizes.
  virtual int list_folders(const std::filesystem::path& directory,
                           std::vector<FolderUsage>& folders) = 0;
};

// The POSIX calls themselves; one instance, shared.
RecordFiles& posix_record_files();

}  // namespace firetrack::app::records
