#pragma once
// The real clock: CLOCK_MONOTONIC, which is std::chrono::steady_clock on
// Linux and the clock V4L2 stamps frames with. The one place that reads it
// as a hal::Timestamp: the drivers take a hal::Clock (this one on the robot,
// a test's own in the tests); code that has no Clock to take calls
// monotonic_now().

#include <chrono>

#include "firetrack/hal/clock.hpp"

namespace firetrack::hal {

inline Timestamp monotonic_now() {
  return std::chrono::time_point_cast<Duration>(std::chrono::steady_clock::now());
}

class MonotonicClock final : public Clock {
 public:
  Timestamp now() const override { return monotonic_now(); }
};

}  // namespace firetrack::hal
