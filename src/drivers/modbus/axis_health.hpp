#pragma once
// Whether a drive still talks to us: lost after a number of failed polls in
// a row, or when no poll has succeeded for a while (which also covers the
// time the port is closed and nothing can be polled), found again by the
// next good poll. Keeps the reason, for fault_detail.

#include <string>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers::modbus_detail {

class AxisHealth {
 public:
  enum class Change { none, lost, recovered };

  // `since` stands for the last good poll until there is one, so that a
  // drive is not called lost before it has had its chance to answer.
  AxisHealth(int lost_after_failed_polls, hal::Duration lost_after, hal::Timestamp since);

  Change record_good(hal::Timestamp now);
  Change record_failure(hal::Timestamp now, const std::string& error);
  // The time rule alone, for a cycle in which the axis was not polled.
  Change check(hal::Timestamp now);

  bool lost() const { return lost_; }
  const std::string& reason() const { return reason_; }
  hal::Timestamp last_good() const { return last_good_; }

 private:
  Change update(hal::Timestamp now);

  int lost_after_failed_polls_;
  hal::Duration lost_after_;
  hal::Timestamp last_good_;
  int failed_in_a_row_ = 0;
  std::string last_error_;
  bool lost_ = false;
  std::string reason_;
};

}  // namespace firetrack::drivers::modbus_detail
