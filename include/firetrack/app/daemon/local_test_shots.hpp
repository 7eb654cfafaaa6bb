#pragma once
// firetrackd --test-shots: the sequence started locally, by the installer
// at the robot (the service stopped). It puts the controller in
// maintenance, asks for the test shots, and when they end releases
// maintenance and asks the daemon to stop, except where the fire alarm
// ended them: then the daemon carries on as the fire controller, because a
// real fire must not find it gone.

#include <atomic>
#include <cstdint>

#include "firetrack/app/daemon/daemon.hpp"
#include "firetrack/control/test_shots.hpp"

namespace firetrack::app {

enum class LocalTestShotsOutcome {
  pending,   // not ended yet
  complete,  // every shot fired
  aborted,   // ended early (a fault, maintenance refused...): the daemon stops
  alarm,     // the fire alarm ended or refused it: the daemon carries on
};

class LocalTestShots final : public CycleObserver {
 public:
  // `stop` is the daemon's stop request (DaemonSignals::stop).
  explicit LocalTestShots(std::atomic<bool>& stop) : stop_(stop) {}

  void after_cycle(control::Controller& controller, const DaemonStatus& status) override;

  LocalTestShotsOutcome outcome() const { return outcome_; }

 private:
  std::atomic<bool>& stop_;
  bool maintenance_asked_ = false;
  std::uint32_t run_asked_ = 0;  // the sequence number asked for, once asked
  LocalTestShotsOutcome outcome_ = LocalTestShotsOutcome::pending;
};

}  // namespace firetrack::app
