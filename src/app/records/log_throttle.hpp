#pragma once
// At most one log line per interval for a failure that repeats at every
// retry (a full disk), with the number held back in between.

#include <chrono>
#include <cstdint>
#include <optional>

namespace firetrack::app::records::detail {

class LogThrottle {
 public:
  explicit LogThrottle(std::chrono::steady_clock::duration interval) : interval_(interval) {}

  // The number held back since the last line where one may be logged now;
  // nullopt where this one is held back too.
  std::optional<std::uint64_t> allow(std::chrono::steady_clock::time_point now) {
    if (last_ && now - *last_ < interval_) {
      ++held_back_;
      return std::nullopt;
    }
    last_ = now;
    const std::uint64_t held_back = held_back_;
    held_back_ = 0;
    return held_back;
  }

 private:
  std::chrono::steady_clock::duration interval_;
  std::optional<std::chrono::steady_clock::time_point> last_;
  std::uint64_t held_back_ = 0;
};

}  // namespace firetrack::app::records::detail
