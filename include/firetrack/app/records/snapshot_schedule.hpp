#pragma once
// When to take the periodic snapshots while spraying: at the first cycle of
// a spell of spraying and then every period, on the control thread's clock.

#include "firetrack/hal/clock.hpp"

namespace firetrack::app::records {

class SnapshotSchedule {
 public:
  explicit SnapshotSchedule(double period_s) : period_(hal::from_seconds(period_s)) {}

  // Call every cycle; true where a snapshot is due now.
  bool due(hal::Timestamp now, bool spraying) {
    if (!spraying) {
      next_valid_ = false;
      return false;
    }
    if (next_valid_ && now < next_) return false;
    next_ = now + period_;
    next_valid_ = true;
    return true;
  }

 private:
  hal::Duration period_;
  hal::Timestamp next_{};
  bool next_valid_ = false;
};

}  // namespace firetrack::app::records
