// FileCalls on the real file system.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "firetrack/common/file_calls.hpp"

namespace firetrack {
namespace {

class PosixFileCalls final : public FileCalls {
 public:
  int open_truncate(const std::filesystem::path& path, int& fd) override {
    for (;;) {
      fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd >= 0) return 0;
      if (errno != EINTR) return errno;
    }
  }

  int write(int fd, const char* data, std::size_t size_bytes, std::size_t& written_bytes) override {
    written_bytes = 0;
    for (;;) {
      const ssize_t result = ::write(fd, data, size_bytes);
      if (result >= 0) {
        written_bytes = static_cast<std::size_t>(result);
        return 0;
      }
      if (errno != EINTR) return errno;
    }
  }

  int sync(int fd) override {
    for (;;) {
      if (::fsync(fd) == 0) return 0;
      if (errno != EINTR) return errno;
    }
  }

  // Not retried on EINTR: on Linux the descriptor is gone either way.
  int close(int fd) override { return ::close(fd) == 0 ? 0 : errno; }

  int sync_directory(const std::filesystem::path& path) override {
    const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return errno;
    const int error = sync(fd);
    ::close(fd);
    return error;
  }

  int rename(const std::filesystem::path& from, const std::filesystem::path& to) override {
    return ::rename(from.c_str(), to.c_str()) == 0 ? 0 : errno;
  }

  int remove_all(const std::filesystem::path& path) override {
    std::error_code error;
    std::filesystem::remove_all(path, error);
    return error ? error.value() : 0;
  }
};

}  // namespace

FileCalls& posix_file_calls() {
  static PosixFileCalls files;
  return files;
}

}  // namespace firetrack
