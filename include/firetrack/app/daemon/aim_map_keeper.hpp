#pragma once
// Keeps the controller's aim map and learned jet on disk (one file, the
// bins relative to the jet): loaded before the first cycle,
// saved whenever it has changed and no incident is running (after each
// incident, after test shots, after a reset: a copy, written by a thread of
// its own, so the fsyncs never hold up a cycle) and once more when the
// daemon stops.

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>

#include "firetrack/app/aim_map_store.hpp"
#include "firetrack/app/daemon/daemon.hpp"

namespace firetrack::app {

class AimMapKeeper final : public CycleObserver {
 public:
  explicit AimMapKeeper(AimMapStore store);
  ~AimMapKeeper() override;

  void after_cycle(control::Controller& controller, const DaemonStatus& status) override;
  void stopping(const control::Controller& controller,
                std::chrono::steady_clock::time_point deadline) override;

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
