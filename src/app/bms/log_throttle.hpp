#pragma once
// At most one log line per interval for a recurring event (a client refused,
// a malformed frame), with the count of those left out, so that a flood of
// bad traffic cannot flood the log.

#include <chrono>
#include <cstdint>

namespace firetrack::app::bms {

class LogThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LogThrottle(Clock::duration interval) : interval_(interval) {}

  // True when a line may be logged now; `suppressed` is how many were not
  // since the last one.
  bool allow(Clock::time_point now, std::uint64_t& suppressed) {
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
  Clock::duration interval_;
  Clock::time_point last_{};
  bool logged_once_ = false;
  std::uint64_t suppressed_ = 0;
};

}  // namespace firetrack::app::bms
