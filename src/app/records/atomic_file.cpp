#include "atomic_file.hpp"

#include <cerrno>

namespace firetrack::app::records::detail {

FileFailure write_file_atomically(RecordFiles& files, const std::filesystem::path& path,
                                  const char* data, std::size_t size_bytes) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  int fd = -1;
  if (const int error = files.open_truncate(temporary, fd); error != 0) {
    return {error, "create " + temporary.string()};
  }
  FileFailure failure;
  std::size_t done_bytes = 0;
  while (done_bytes < size_bytes) {
    std::size_t written_bytes = 0;
    const int error = files.write(fd, data + done_bytes, size_bytes - done_bytes, written_bytes);
    if (error == 0 && written_bytes == 0) {
      failure = {ENOSPC, "write " + temporary.string()};  // no progress: the disk is full
      break;
    }
    if (error != 0) {
      failure = {error, "write " + temporary.string()};
      break;
    }
    done_bytes += written_bytes;
  }
  if (failure.error == 0) {
    if (const int error = files.sync(fd); error != 0) {
      failure = {error, "fsync " + temporary.string()};
    }
  }
  if (const int error = files.close(fd); error != 0 && failure.error == 0) {
    failure = {error, "close " + temporary.string()};
  }
  if (failure.error == 0) {
    if (const int error = files.rename(temporary, path); error != 0) {
      failure = {error, "rename " + temporary.string() + " to " + path.filename().string()};
    }
  }
  if (failure.error != 0) {
    files.remove_all(temporary);  // best effort: a full disk wants the space back
    return failure;
  }
  if (const int error = files.sync_directory(path.parent_path()); error != 0) {
    return {error, "fsync " + path.parent_path().string()};
  }
  return {};
}

}  // namespace firetrack::app::records::detail
