#pragma once
// At most one log line per interval for something that can repeat at every
// frame, retry or request (a dropped frame, a full disk, a malformed
// request), with the number held back in between, so that no flood of bad
// input can flood the log.

#include <chrono>
#include <cstdint>
#include <optional>

namespace firetrack {

class LogThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LogThrottle(Clock::duration interval) : interval_(interval) {}

  // Where a line may be logged now, how many were held back since the last
  // one; nullopt where this one is held back too.
  std::optional<std::uint64_t> allow(Clock::time_point now) {
    if (last_ && now - *last_ < interval_) {
      ++held_back_;
      return std::nullopt;
    }
    last_ = now;
    const std::uint64_t held_back = held_back_;
    held_back_ = 0;
    return held_back;
  }

  // The same, for an if: true where a line may be logged, `held_back` then
  // set.
  bool allow(Clock::time_point now, std::uint64_t& held_back) {
    const std::optional<std::uint64_t> allowed = allow(now);
    if (allowed) held_back = *allowed;
    return allowed.has_value();
  }

 private:
  Clock::duration interval_;
  std::optional<Clock::time_point> last_;
  std::uint64_t held_back_ = 0;
};

}  // namespace firetrack
