#include "firetrack/common/durable_file.hpp"

#include <cerrno>
#include <stdexcept>

#include "firetrack/common/errno_text.hpp"

namespace firetrack {

std::string WriteFailure::message() const { return operation + ": " + errno_text(error); }

std::optional<WriteFailure> write_file_durably(FileCalls& files, const std::filesystem::path& path,
                                               std::string_view data) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  int fd = -1;
  if (const int error = files.open_truncate(temporary, fd); error != 0) {
    return WriteFailure{error, "create " + temporary.string()};
  }
  std::optional<WriteFailure> failure;
  std::size_t done_bytes = 0;
  while (done_bytes < data.size()) {
    std::size_t written_bytes = 0;
    const int error =
        files.write(fd, data.data() + done_bytes, data.size() - done_bytes, written_bytes);
    if (error != 0 || written_bytes == 0) {
      // No progress without an error is a full disk too.
      failure = WriteFailure{error != 0 ? error : ENOSPC, "write " + temporary.string()};
      break;
    }
    done_bytes += written_bytes;
  }
  if (!failure) {
    if (const int error = files.sync(fd); error != 0) {
      failure = WriteFailure{error, "fsync " + temporary.string()};
    }
  }
  // Closed whatever happened before; its own failure counts only where
  // nothing else failed (a close error can be a deferred write error).
  if (const int error = files.close(fd); error != 0 && !failure) {
    failure = WriteFailure{error, "close " + temporary.string()};
  }
  if (!failure) {
    if (const int error = files.rename(temporary, path); error != 0) {
      failure =
          WriteFailure{error, "rename " + temporary.string() + " to " + path.filename().string()};
    }
  }
  if (failure) {
    files.remove_all(temporary);  // best effort: the failure reported is the first one
    return failure;
  }
  const std::filesystem::path folder =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  if (const int error = files.sync_directory(folder); error != 0) {
    return WriteFailure{error, "fsync the folder " + folder.string()};
  }
  return std::nullopt;
}

void write_file_durably(const std::filesystem::path& path, std::string_view data) {
  if (const auto failure = write_file_durably(posix_file_calls(), path, data)) {
    throw std::runtime_error("cannot " + failure->message());
  }
}

}  // namespace firetrack
