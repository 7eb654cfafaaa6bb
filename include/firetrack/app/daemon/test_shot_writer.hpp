#pragma once
// Writes each test-shot sequence's shots file (docs/commissioning-shots.md)
// once the sequence has ended, complete or aborted with shots fired, from a
// thread of its own: the fsyncs never hold up a cycle. It logs each shot as
// it settles, so that the installer can follow the sequence in the journal.

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "firetrack/app/daemon/daemon.hpp"
#include "firetrack/control/test_shots.hpp"

namespace firetrack::app {

// The shots file's text: one [[shot]] per shot whose landing point settled
// (the format firetrack-calibrate fit-compensation reads); the shots that
// never settled, the outcome and `written_at` as comments.
std::string format_shots_file(const control::TestShotRun& run, std::string_view written_at);

class TestShotWriter final : public CycleObserver {
 public:
  explicit TestShotWriter(std::filesystem::path directory);
  ~TestShotWriter() override;

  void after_cycle(control::Controller& controller, const DaemonStatus& status) override;
  void stopping(const control::Controller& controller,
                std::chrono::steady_clock::time_point deadline) override;

 private:
  void run();
  void stop_writer();
  void write(const control::TestShotRun& run);

  std::filesystem::path directory_;
  std::uint32_t handled_run_ = 0;
  std::uint32_t announced_run_ = 0;
  std::size_t logged_shots_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<control::TestShotRun> pending_;
  bool stop_ = false;
  std::thread writer_;
};

}  // namespace firetrack::app
