#include "firetrack/app/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace firetrack::app {
namespace {

[[noreturn]] void fail(const std::string& step, const std::filesystem::path& path, int error) {
  throw std::runtime_error(step + " " + path.string() + ": " + std::strerror(error));
}

void write_all(int fd, std::string_view data, const std::filesystem::path& path) {
  std::size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = ::write(fd, data.data() + written, data.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      fail("cannot write", path, error);
    }
    written += static_cast<std::size_t>(n);
  }
}

}  // namespace

void write_file_durably(const std::filesystem::path& path, std::string_view data) {
  const std::filesystem::path folder =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const std::filesystem::path temporary = path.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create", temporary, errno);
  write_all(fd, data, temporary);
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    fail("cannot fsync", temporary, error);
  }
  if (::close(fd) != 0) fail("cannot close", temporary, errno);
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail("cannot rename " + temporary.string() + " to", path, error);
  }
  const int folder_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder_fd < 0) fail("cannot open the folder", folder, errno);
  const int synced = ::fsync(folder_fd);
  const int error = errno;
  ::close(folder_fd);
  if (synced != 0) fail("cannot fsync the folder", folder, error);
}

}  // namespace firetrack::app
