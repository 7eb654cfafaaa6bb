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

  int linked(int fd, bool& is_linked) override {
    struct stat status {};
    if (::fstat(fd, &status) != 0) return errno;
    is_linked = status.st_nlink > 0;
    return 0;
  }

  // The calls a durable write makes are the common ones.
  int open_truncate(const fs::path& path, int& fd) override {
    return common().open_truncate(path, fd);
  }
  int write(int fd, const char* data, std::size_t size_bytes, std::size_t& written_bytes) override {
    return common().write(fd, data, size_bytes, written_bytes);
  }
  int sync(int fd) override { return common().sync(fd); }
  int close(int fd) override { return common().close(fd); }
  int sync_directory(const fs::path& path) override { return common().sync_directory(path); }
  int rename(const fs::path& from, const fs::path& to) override {
    return common().rename(from, to);
  }
  int remove_all(const fs::path& path) override { return common().remove_all(path); }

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

 private:
  static FileCalls& common() { return posix_file_calls(); }
};

}  // namespace

RecordFiles& posix_record_files() {
  static PosixRecordFiles files;
  return files;
}

}  // namespace firetrack::app::records
