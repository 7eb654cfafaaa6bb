#include "axis_health.hpp"

#include <cstdio>

namespace firetrack::drivers::modbus_detail {

AxisHealth::AxisHealth(int lost_after_failed_polls, hal::Duration lost_after, hal::Timestamp since)
    : lost_after_failed_polls_(lost_after_failed_polls),
      lost_after_(lost_after),
      last_good_(since) {}

AxisHealth::Change AxisHealth::record_good(hal::Timestamp now) {
  last_good_ = now;
  failed_in_a_row_ = 0;
  last_error_.clear();
  return update(now);
}

AxisHealth::Change AxisHealth::record_failure(hal::Timestamp now, const std::string& error) {
  ++failed_in_a_row_;
  last_error_ = error;
  return update(now);
}

AxisHealth::Change AxisHealth::check(hal::Timestamp now) { return update(now); }

AxisHealth::Change AxisHealth::update(hal::Timestamp now) {
  const bool too_many = failed_in_a_row_ >= lost_after_failed_polls_;
  const bool too_long = now - last_good_ >= lost_after_;
  const bool lost = failed_in_a_row_ > 0 && (too_many || too_long);
  if (lost) {
    char head[96];
    if (too_many) {
      std::snprintf(head, sizeof head, "%d failed polls in a row", failed_in_a_row_);
    } else {
      std::snprintf(head, sizeof head, "no good answer for %.2f s", hal::seconds(now - last_good_));
    }
    reason_ = std::string(head) + "; last: " + last_error_;
  }
  const Change change = lost == lost_ ? Change::none : (lost ? Change::lost : Change::recovered);
  lost_ = lost;
  if (!lost_) reason_.clear();
  return change;
}

}  // namespace firetrack::drivers::modbus_detail
