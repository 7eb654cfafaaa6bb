#pragma once
// One line's health: why it last failed (kept for the fault record), when it
// may be reopened, and a log that says so without flooding: the first
// failure and any new reason at once, a failure that goes on at most once
// per repeat interval with how often it recurred, and the recovery.

#include <string>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers {

struct LineRecoveryTiming {
  // A failed line is reopened no sooner than this after the last attempt:
  // reopening is cheap, but a vanished chip need not be searched every cycle.
  hal::Duration reopen_interval = std::chrono::seconds(1);
  hal::Duration log_repeat_interval = std::chrono::seconds(10);
};

class LineHealth {
 public:
  LineHealth(std::string role, const hal::Clock& clock, LineRecoveryTiming timing = {});

  // Records a failure; `reason` names the chip and line.
  void failed(const std::string& reason);
  // Records a success; logs the recovery after a failure.
  void succeeded();
  // Whether a closed line may be reopened now; counts as an attempt.
  bool reopen_due();
  // Marks the line closed after a failure, so that the next reopen waits.
  void closed();

  bool failing() const { return !reason_.empty(); }
  // "role: reason"; empty while healthy.
  const std::string& reason() const { return reason_; }

 private:
  std::string role_;
  const hal::Clock& clock_;
  LineRecoveryTiming timing_;
  std::string reason_;
  hal::Timestamp last_logged_;
  long long failures_since_log_ = 0;
  hal::Timestamp last_open_attempt_;
};

}  // namespace firetrack::drivers
