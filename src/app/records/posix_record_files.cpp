// The records' file operations on the real file system.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "firetrack/app/records/record_files.hpp"

namespace firetrack::app::records {
namespace {

namespace fs = std::filesystem;

int error_of(const std::error_code& error) { return error ? error.value() : 0; }

std::uint64_t folder_bytes(const fs::path& folder) {
  std::uint64_t bytes = 0;
  std::error_code error;
  for (fs::recursive_directory_iterator entry(folder, error), end; !error && entry != end;
       entry.increment(error)) {
    std::error_code size_error;
    if (entry->is_regular_file(size_error)) {
      const auto size = entry->file_size(size_error);
      if (!size_error) bytes += size;
    }
  }
  return bytes;
}

class PosixRecordFiles final : public RecordFiles {
 public:
  int make_directories(const fs::path& path) override {
    std::error_code error;
    fs::create_directories(path, error);
    return error_of(error);
  }

  int open_append(const fs::path& path, int& fd, std::uint64_t& size_bytes) override {
    fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return errno;
    struct stat status {};
    if (::fstat(fd, &status) != 0) {
      const int error = errno;
      ::close(fd);
      fd = -1;
      return error;
    }
    size_bytes = static_cast<std::uint64_t>(status.st_size);
    return 0;
  }

  int open_truncate(const fs::path& path, int& fd) override {
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    return fd < 0 ? errno : 0;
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

  int linked(int fd, bool& is_linked) override {
    struct stat status {};
    if (::fstat(fd, &status) != 0) return errno;
    is_linked = status.st_nlink > 0;
    return 0;
  }

  // Not retried on EINTR: on Linux the descriptor is gone either way.
  int close(int fd) override { return ::close(fd) == 0 ? 0 : errno; }

  int sync_directory(const fs::path& path) override {
    const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return errno;
    const int error = sync(fd);
    ::close(fd);
    return error;
  }

  int rename(const fs::path& from, const fs::path& to) override {
    return ::rename(from.c_str(), to.c_str()) == 0 ? 0 : errno;
  }

  int remove_all(const fs::path& path) override {
    std::error_code error;
    fs::remove_all(path, error);
    return error_of(error);
  }

  int list_folders(const fs::path& directory, std::vector<FolderUsage>& folders) override {
    folders.clear();
    std::error_code error;
    for (fs::directory_iterator entry(directory, error), end; !error && entry != end;
         entry.increment(error)) {
      std::error_code kind_error;
      if (!entry->is_directory(kind_error) || entry->is_symlink(kind_error)) continue;
      folders.push_back({entry->path().filename().string(), folder_bytes(entry->path())});
    }
    return error_of(error);
  }
};

}  // namespace

RecordFiles& posix_record_files() {
  static PosixRecordFiles files;
  return files;
}

}  // namespace firetrack::app::records
