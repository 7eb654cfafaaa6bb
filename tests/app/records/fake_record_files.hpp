#pragma once
// RecordFiles on the real file system, with failures and stalls on demand:
// a chosen operation fails with a chosen errno, or the next one blocks
// until the test lets it go.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firetrack/app/records/record_files.hpp"

namespace firetrack::app::records::testing {

enum class FileOp {
  make_directories,
  open_append,
  open_truncate,
  write,
  sync,
  linked,
  close,
  sync_directory,
  rename,
  remove_all,
  list_folders,
};

class FakeRecordFiles final : public RecordFiles {
 public:
  explicit FakeRecordFiles(RecordFiles& real = posix_record_files()) : real_(real) {}

  // Every call of `op` whose path contains `path_part` fails with `error`
  // until stop_failing(). For write, `partial_bytes` > 0 makes the first
  // failing call a short write of that many bytes instead (as a disk that
  // fills up mid-write does), and the later ones fail.
  void fail(FileOp op, int error, std::string path_part = {}, std::size_t partial_bytes = 0);
  void stop_failing();
  // The next call of `op` whose path contains `path_part` blocks until
  // release(); a write first writes `write_first_bytes` of its data.
  void block(FileOp op, std::string path_part = {}, std::size_t write_first_bytes = 0);
  bool wait_until_blocked();
  void release();
  int failures() const;
  // How often `op` was called, failed or not.
  int calls(FileOp op) const;
  // When each call of `op` on a path containing `path_part` began.
  std::vector<std::chrono::steady_clock::time_point> call_times(FileOp op,
                                                                const std::string& path_part) const;

  int make_directories(const std::filesystem::path& path) override;
  int open_append(const std::filesystem::path& path, int& fd, std::uint64_t& size_bytes) override;
  int open_truncate(const std::filesystem::path& path, int& fd) override;
  int write(int fd, const char* data, std::size_t size_bytes, std::size_t& written_bytes) override;
  int sync(int fd) override;
  int linked(int fd, bool& is_linked) override;
  int close(int fd) override;
  int sync_directory(const std::filesystem::path& path) override;
  int rename(const std::filesystem::path& from, const std::filesystem::path& to) override;
  int remove_all(const std::filesystem::path& path) override;
  int list_folders(const std::filesystem::path& directory,
                   std::vector<FolderUsage>& folders) override;

 private:
  struct Failure {
    FileOp op;
    int error;
    std::string path_part;
    std::size_t partial_bytes;
  };
  struct Block {
    FileOp op;
    std::string path_part;
    std::size_t write_first_bytes;
  };

  // Where a block matches: takes it and says how many bytes to write first.
  bool take_block(FileOp op, const std::string& path, std::size_t& write_first_bytes);
  void wait_for_release();
  // The failure that matches, if any (counted).
  std::optional<Failure> matching_failure(FileOp op, const std::string& path);
  // Blocks and fails as set up; the error to return, 0 for none.
  int gate(FileOp op, const std::string& path);
  void count(FileOp op, const std::string& path);
  std::string path_of(int fd);

  RecordFiles& real_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Failure> failure_;
  bool partial_done_ = false;
  std::optional<Block> block_;
  bool blocked_ = false;
  bool released_ = false;
  int failures_ = 0;
  std::map<int, std::string> paths_;
  std::map<FileOp, int> calls_;
  struct Call {
    FileOp op;
    std::string path;
    std::chrono::steady_clock::time_point at;
  };
  std::vector<Call> calls_log_;
};

}  // namespace firetrack::app::records::testing
