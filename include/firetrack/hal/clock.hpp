#pragma once
// Time as the control code sees it. Every timestamp in firetrack is on one
// monotonic clock (CLOCK_MONOTONIC on the daemon, which is also what V4L2
// stamps frames with; a virtual clock in the simulator), so that frame
// capture times, filter moves and fault deadlines compare directly.

#include <chrono>

namespace firetrack::hal {

using Duration = std::chrono::nanoseconds;
// A time point on the monotonic clock, counted from an arbitrary epoch.
using Timestamp = std::chrono::time_point<std::chrono::steady_clock, Duration>;

inline double seconds(Duration duration) { return std::chrono::duration<double>(duration).count(); }
inline Duration from_seconds(double seconds_value) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(seconds_value));
}

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Timestamp now() const = 0;
};

}  // namespace firetrack::hal
