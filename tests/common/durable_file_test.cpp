// Writing a file durably: the new contents arrive whole, and a failure at
// any step leaves the old file as it was, removes the temporary and says
// which step failed, on which path, and why.

#include "firetrack/common/durable_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>

namespace firetrack {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

enum class Step { open_truncate, write, sync, close, rename, sync_directory };

// The real calls, with one step failing on demand; writes may also be cut
// short (`write_at_most_bytes`) or make no progress at all.
class FailingFileCalls final : public FileCalls {
 public:
  std::optional<Step> failing;
  int error = EIO;
  std::size_t write_at_most_bytes = 0;  // 0: as many as asked
  bool write_makes_no_progress = false;
  std::vector<fs::path> synced_directories;

  int open_truncate(const fs::path& path, int& fd) override {
    if (fails(Step::open_truncate)) return error;
    return real().open_truncate(path, fd);
  }
  int write(int fd, const char* data, std::size_t size_bytes, std::size_t& written_bytes) override {
    written_bytes = 0;
    if (fails(Step::write)) return error;
    if (write_makes_no_progress) return 0;
    if (write_at_most_bytes > 0) size_bytes = std::min(size_bytes, write_at_most_bytes);
    return real().write(fd, data, size_bytes, written_bytes);
  }
  int sync(int fd) override { return fails(Step::sync) ? error : real().sync(fd); }
  int close(int fd) override {
    const int closed = real().close(fd);  // the descriptor goes either way
    return fails(Step::close) ? error : closed;
  }
  int sync_directory(const fs::path& path) override {
    synced_directories.push_back(path);
    return fails(Step::sync_directory) ? error : real().sync_directory(path);
  }
  int rename(const fs::path& from, const fs::path& to) override {
    return fails(Step::rename) ? error : real().rename(from, to);
  }
  int remove_all(const fs::path& path) override { return real().remove_all(path); }

 private:
  bool fails(Step step) const { return failing == step; }
  static FileCalls& real() { return posix_file_calls(); }
};

class DurableFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "firetrack-durable-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    folder_ = pattern;
  }
  void TearDown() override { fs::remove_all(folder_); }

  fs::path path() const { return folder_ / "aim-map.json"; }
  fs::path temporary() const { return folder_ / "aim-map.json.tmp"; }
  static std::string contents(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void write_old() {
    std::ofstream(path(), std::ios::binary) << "old contents";
    ASSERT_EQ(contents(path()), "old contents");
  }

  fs::path folder_;
};

TEST_F(DurableFile, WritesTheWholeFileAndLeavesNoTemporary) {
  FailingFileCalls files;
  EXPECT_FALSE(write_file_durably(files, path(), "{\"bins\": []}\n"));
  EXPECT_EQ(contents(path()), "{\"bins\": []}\n");
  EXPECT_FALSE(fs::exists(temporary()));
  EXPECT_EQ(files.synced_directories, std::vector<fs::path>{folder_});
}

TEST_F(DurableFile, ReplacesTheOldContentsAndWritesEmptyFiles) {
  write_old();
  write_file_durably(path(), "new");
  EXPECT_EQ(contents(path()), "new");
  write_file_durably(path(), "");
  EXPECT_TRUE(fs::exists(path()));
  EXPECT_EQ(fs::file_size(path()), 0u);
}

TEST_F(DurableFile, ShortWritesAreCarriedOnUntilEverythingIsWritten) {
  FailingFileCalls files;
  files.write_at_most_bytes = 3;
  const std::string data(1000, 'x');
  EXPECT_FALSE(write_file_durably(files, path(), data));
  EXPECT_EQ(contents(path()), data);
}

TEST_F(DurableFile, ALeftoverTemporaryIsWrittenOver) {
  std::ofstream(temporary()) << "half a file from a power cut, longer than the new one";
  write_file_durably(path(), "whole");
  EXPECT_EQ(contents(path()), "whole");
  EXPECT_FALSE(fs::exists(temporary()));
}

TEST_F(DurableFile, APathWithoutAFolderSyncsTheCurrentFolder) {
  const fs::path was = fs::current_path();
  fs::current_path(folder_);
  FailingFileCalls files;
  const auto failure = write_file_durably(files, "bare.txt", "here");
  fs::current_path(was);
  EXPECT_FALSE(failure) << failure->message();
  EXPECT_EQ(contents(folder_ / "bare.txt"), "here");
  EXPECT_EQ(files.synced_directories, std::vector<fs::path>{"."});
}

struct FailingStep {
  Step step;
  const char* operation;  // how the failure names the step
};

class DurableFileFailure : public DurableFile, public ::testing::WithParamInterface<FailingStep> {};

TEST_P(DurableFileFailure, LeavesTheOldFileIntactAndNamesTheStepThePathAndTheReason) {
  write_old();
  FailingFileCalls files;
  files.failing = GetParam().step;
  files.error = ENOSPC;
  const auto failure = write_file_durably(files, path(), "new contents that never arrive");
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->error, ENOSPC);
  std::string expected = GetParam().operation;
  expected += " ";
  expected += temporary().string();
  if (GetParam().step == Step::rename) expected += " to aim-map.json";
  EXPECT_EQ(failure->operation, expected);
  EXPECT_EQ(failure->message(), failure->operation + ": No space left on device (ENOSPC)");
  EXPECT_EQ(contents(path()), "old contents");
  EXPECT_FALSE(fs::exists(temporary()));
  EXPECT_TRUE(files.synced_directories.empty());  // nothing renamed, nothing to make durable
}

INSTANTIATE_TEST_SUITE_P(EachStep, DurableFileFailure,
                         ::testing::Values(FailingStep{Step::open_truncate, "create"},
                                           FailingStep{Step::write, "write"},
                                           FailingStep{Step::sync, "fsync"},
                                           FailingStep{Step::close, "close"},
                                           FailingStep{Step::rename, "rename"}));

TEST_F(DurableFile, AWriteWithoutProgressIsAFullDisk) {
  write_old();
  FailingFileCalls files;
  files.write_makes_no_progress = true;
  const auto failure = write_file_durably(files, path(), "data");
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->error, ENOSPC);
  EXPECT_EQ(failure->operation, "write " + temporary().string());
  EXPECT_EQ(contents(path()), "old contents");
  EXPECT_FALSE(fs::exists(temporary()));
}

TEST_F(DurableFile, AFailedFolderSyncIsReportedWithTheNewContentsInPlace) {
  write_old();
  FailingFileCalls files;
  files.failing = Step::sync_directory;
  const auto failure = write_file_durably(files, path(), "new");
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->message(),
            "fsync the folder " + folder_.string() + ": " + "Input/output error (EIO)");
  EXPECT_EQ(contents(path()), "new");  // renamed; only its durability is in doubt
}

TEST_F(DurableFile, TheThrowingFormSaysCannotWithTheStepThePathAndTheReason) {
  const fs::path missing = folder_ / "no-such-folder" / "file.txt";
  try {
    write_file_durably(missing, "data");
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()),
              "cannot create " + missing.string() + ".tmp: No such file or directory (ENOENT)");
  }
}

}  // namespace
}  // namespace firetrack
