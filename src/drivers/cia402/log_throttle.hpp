#pragma once
// At most one log line per interval for a recurring condition (malformed
// frames, a full transmit queue), with the count of those left out.

#include <cstdint>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers {

class LogThrottle {
 public:
  explicit LogThrottle(hal::Duration interval) : interval_(interval) {}

  // True when a line may be logged now; `suppressed` is how many were not
  // since the last one.
  bool allow(hal::Timestamp now, std::uint64_t& suppressed) {
    if (logged_once_ && now - last_ < interval_) {
      ++suppressed_;
      return false;
    }
    suppressed = suppressed_;
    suppressed_ = 0;
    last_ = now;
    logged_once_ = true;
    return true;
  }

 private:
  hal::Duration interval_;
  hal::Timestamp last_{};
  bool logged_once_ = false;
  std::uint64_t suppressed_ = 0;
};

}  // namespace firetrack::drivers
