#pragma once
// The few file calls that writing a whole file durably makes, behind an
// interface so that tests can make them fail (ENOSPC, EIO) or block. Each
// returns 0 on success or the errno value of the failure; none throws.

#include <cstddef>
#include <filesystem>

namespace firetrack {

class FileCalls {
 public:
  virtual ~FileCalls() = default;
  // O_WRONLY | O_CREAT | O_TRUNC, mode 0644.
  virtual int open_truncate(const std::filesystem::path& path, int& fd) = 0;
  // Exactly one write(): `written_bytes` may be fewer than asked (a full
  // disk), and is set on failure too (to 0).
  virtual int write(int fd, const char* data, std::size_t size_bytes,
                    std::size_t& written_bytes) = 0;
  virtual int sync(int fd) = 0;
  virtual int close(int fd) = 0;
  // fsync of a directory, so that the names in it are durable.
  virtual int sync_directory(const std::filesystem::path& path) = 0;
  virtual int rename(const std::filesystem::path& from, const std::filesystem::path& to) = 0;
  // rm -r: a missing path is success.
  virtual int remove_all(const std::filesystem::path& path) = 0;
};

// The POSIX calls themselves (EINTR retried, descriptors close-on-exec);
// one stateless instance, shared.
FileCalls& posix_file_calls();

}  // namespace firetrack
