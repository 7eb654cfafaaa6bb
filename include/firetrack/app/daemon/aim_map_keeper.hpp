#pragma once
// Keeps the controller's aim map and learned jet on disk (one file, the
// bins relative to the jet): loaded before the first cycle,
// saved whenever it has changed and no incident is running (after each
// incident, after test shots, after a reset: a copy, written by a thread of
// its own, so the fsyncs never hold up a cycle) and once more when the
// daemon stops. A failed save is never silent: it sets the daemon's
// aim_map_not_saved warning (BMS register 47) until a save succeeds, is
// counted, and is reported again at stop, where the last outcome decides
// the exit status.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "firetrack/app/calibration/aim_map_store.hpp"
#include "firetrack/app/daemon/daemon.hpp"

namespace firetrack::app {

class AimMapKeeper final : public CycleObserver {
 public:
  explicit AimMapKeeper(AimMapStore store, DaemonWarnings* warnings = nullptr);
  ~AimMapKeeper() override;

  void after_cycle(control::Controller& controller, const DaemonStatus& status) override;
  void stopping(const control::Controller& controller,
                std::chrono::steady_clock::time_point deadline) override;

  // Saves that failed since start, and whether the last one did (after
  // stopping(): the save at stop).
  std::uint64_t failed_saves() const { return failed_saves_.load(); }
  bool last_save_failed() const { return last_save_failed_.load(); }

 private:
  void run();
  void stop_writer();
  struct Learned {
    control::AimMap map;
    StoredJet jet;
  };
  void load(control::Controller& controller);
  void save(const Learned& learned);

  AimMapStore store_;
  DaemonWarnings* warnings_;
  std::atomic<std::uint64_t> failed_saves_{0};
  std::atomic<bool> last_save_failed_{false};
  std::string last_error_;  // under mutex_
  bool loaded_ = false;
  // The revisions last handed to the writer: the map's and the jet's.
  std::uint64_t saved_revision_ = 0;
  std::uint64_t saved_jet_revision_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Learned> pending_;
  bool stop_ = false;
  std::thread writer_;
};

}  // namespace firetrack::app
