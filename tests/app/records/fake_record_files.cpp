#include "fake_record_files.hpp"

#include <algorithm>
#include <chrono>

namespace firetrack::app::records::testing {

namespace fs = std::filesystem;

void FakeRecordFiles::fail(FileOp op, int error, std::string path_part, std::size_t partial_bytes) {
  const std::lock_guard lock(mutex_);
  failure_ = Failure{op, error, std::move(path_part), partial_bytes};
  partial_done_ = false;
}

void FakeRecordFiles::stop_failing() {
  const std::lock_guard lock(mutex_);
  failure_.reset();
}

void FakeRecordFiles::block(FileOp op, std::string path_part, std::size_t write_first_bytes) {
  const std::lock_guard lock(mutex_);
  block_ = Block{op, std::move(path_part), write_first_bytes};
  released_ = false;
}

bool FakeRecordFiles::wait_until_blocked() {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::seconds(5), [this] { return blocked_; });
}

void FakeRecordFiles::release() {
  const std::lock_guard lock(mutex_);
  released_ = true;
  changed_.notify_all();
}

int FakeRecordFiles::failures() const {
  const std::lock_guard lock(mutex_);
  return failures_;
}

bool FakeRecordFiles::take_block(FileOp op, const std::string& path,
                                 std::size_t& write_first_bytes) {
  const std::lock_guard lock(mutex_);
  if (!block_ || block_->op != op || path.find(block_->path_part) == std::string::npos) {
    return false;
  }
  write_first_bytes = block_->write_first_bytes;
  block_.reset();
  return true;
}

void FakeRecordFiles::wait_for_release() {
  std::unique_lock lock(mutex_);
  blocked_ = true;
  changed_.notify_all();
  changed_.wait(lock, [this] { return released_; });
  blocked_ = false;
}

std::optional<FakeRecordFiles::Failure> FakeRecordFiles::matching_failure(FileOp op,
                                                                          const std::string& path) {
  const std::lock_guard lock(mutex_);
  if (!failure_ || failure_->op != op || path.find(failure_->path_part) == std::string::npos) {
    return std::nullopt;
  }
  ++failures_;
  Failure failure = *failure_;
  if (failure.partial_bytes > 0) {
    if (partial_done_) failure.partial_bytes = 0;
    partial_done_ = true;
  }
  return failure;
}

int FakeRecordFiles::calls(FileOp op) const {
  const std::lock_guard lock(mutex_);
  const auto found = calls_.find(op);
  return found == calls_.end() ? 0 : found->second;
}

std::vector<std::chrono::steady_clock::time_point> FakeRecordFiles::call_times(
    FileOp op, const std::string& path_part) const {
  const std::lock_guard lock(mutex_);
  std::vector<std::chrono::steady_clock::time_point> times;
  for (const Call& call : calls_log_) {
    if (call.op == op && call.path.find(path_part) != std::string::npos) {
      times.push_back(call.at);
    }
  }
  return times;
}

void FakeRecordFiles::count(FileOp op, const std::string& path) {
  const auto now = std::chrono::steady_clock::now();
  const std::lock_guard lock(mutex_);
  ++calls_[op];
  calls_log_.push_back({op, path, now});
}

int FakeRecordFiles::gate(FileOp op, const std::string& path) {
  count(op, path);
  std::size_t ignored = 0;
  if (take_block(op, path, ignored)) wait_for_release();
  const auto failure = matching_failure(op, path);
  return failure ? failure->error : 0;
}

std::string FakeRecordFiles::path_of(int fd) {
  const std::lock_guard lock(mutex_);
  const auto found = paths_.find(fd);
  return found == paths_.end() ? std::string() : found->second;
}

int FakeRecordFiles::make_directories(const fs::path& path) {
  if (const int error = gate(FileOp::make_directories, path.string())) return error;
  return real_.make_directories(path);
}

int FakeRecordFiles::open_append(const fs::path& path, int& fd, std::uint64_t& size_bytes) {
  if (const int error = gate(FileOp::open_append, path.string())) return error;
  const int error = real_.open_append(path, fd, size_bytes);
  if (error == 0) {
    const std::lock_guard lock(mutex_);
    paths_[fd] = path.string();
  }
  return error;
}

int FakeRecordFiles::open_truncate(const fs::path& path, int& fd) {
  if (const int error = gate(FileOp::open_truncate, path.string())) return error;
  const int error = real_.open_truncate(path, fd);
  if (error == 0) {
    const std::lock_guard lock(mutex_);
    paths_[fd] = path.string();
  }
  return error;
}

int FakeRecordFiles::write(int fd, const char* data, std::size_t size_bytes,
                           std::size_t& written_bytes) {
  written_bytes = 0;
  const std::string path = path_of(fd);
  count(FileOp::write, path);
  std::size_t first_bytes = 0;
  if (take_block(FileOp::write, path, first_bytes)) {
    if (first_bytes > 0) {
      std::size_t done = 0;
      real_.write(fd, data, std::min(first_bytes, size_bytes), done);
      written_bytes += done;
      data += done;
      size_bytes -= done;
    }
    wait_for_release();
  }
  if (const auto failure = matching_failure(FileOp::write, path)) {
    if (failure->partial_bytes == 0) return failure->error;
    std::size_t done = 0;
    real_.write(fd, data, std::min(failure->partial_bytes, size_bytes), done);
    written_bytes += done;
    return 0;
  }
  std::size_t done = 0;
  const int error = real_.write(fd, data, size_bytes, done);
  written_bytes += done;
  return error;
}

int FakeRecordFiles::sync(int fd) {
  if (const int error = gate(FileOp::sync, path_of(fd))) return error;
  return real_.sync(fd);
}

int FakeRecordFiles::linked(int fd, bool& is_linked) {
  if (const int error = gate(FileOp::linked, path_of(fd))) return error;
  return real_.linked(fd, is_linked);
}

int FakeRecordFiles::close(int fd) {
  const std::string path = path_of(fd);
  {
    const std::lock_guard lock(mutex_);
    paths_.erase(fd);
  }
  const int real_error = real_.close(fd);
  if (const int error = gate(FileOp::close, path)) return error;
  return real_error;
}

int FakeRecordFiles::sync_directory(const fs::path& path) {
  if (const int error = gate(FileOp::sync_directory, path.string())) return error;
  return real_.sync_directory(path);
}

int FakeRecordFiles::rename(const fs::path& from, const fs::path& to) {
  if (const int error = gate(FileOp::rename, from.string())) return error;
  return real_.rename(from, to);
}

int FakeRecordFiles::remove_all(const fs::path& path) {
  if (const int error = gate(FileOp::remove_all, path.string())) return error;
  return real_.remove_all(path);
}

int FakeRecordFiles::list_folders(const fs::path& directory, std::vector<FolderUsage>& folders) {
  if (const int error = gate(FileOp::list_folders, directory.string())) return error;
  return real_.list_folders(directory, folders);
}

}  // namespace firetrack::app::records::testing
