#pragma once
// The few file operations the incident records make, behind an interface
// so that tests can make them fail (ENOSPC, EIO) or block on demand. Each
// returns 0 on success or the errno value of the failure; none throws.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace firetrack::app::records {

struct FolderUsage {
  std::string name;         // the folder's name inside the listed directory
  std::uint64_t bytes = 0;  // every regular file in it, recursively
};

class RecordFiles {
 public:
  virtual ~RecordFiles() = default;
  // mkdir -p: an existing directory is success.
  virtual int make_directories(const std::filesystem::path& path) = 0;
  // O_WRONLY | O_APPEND | O_CREAT; `size_bytes` is the file's size once open.
  virtual int open_append(const std::filesystem::path& path, int& fd,
                          std::uint64_t& size_bytes) = 0;
  // O_WRONLY | O_CREAT | O_TRUNC.
  virtual int open_truncate(const std::filesystem::path& path, int& fd) = 0;
  // Exactly one write(): `written_bytes` may be fewer than asked (a full
  // disk), and is set on failure too (to 0).
  virtual int write(int fd, const char* data, std::size_t size_bytes,
                    std::size_t& written_bytes) = 0;
  virtual int sync(int fd) = 0;
  // Whether the open file still has a name (its folder was not removed).
  virtual int linked(int fd, bool& is_linked) = 0;
  virtual int close(int fd) = 0;
  // fsync of a directory, so that the names in it are durable.
  virtual int sync_directory(const std::filesystem::path& path) = 0;
  virtual int rename(const std::filesystem::path& from, const std::filesystem::path& to) = 0;
  // rm -r: a missing path is success.
  virtual int remove_all(const std::filesystem::path& path) = 0;
  // The sub-folders of `directory` with their sizes.
  virtual int list_folders(const std::filesystem::path& directory,
                           std::vector<FolderUsage>& folders) = 0;
};

// The POSIX calls themselves; one instance, shared.
RecordFiles& posix_record_files();

}  // namespace firetrack::app::records
