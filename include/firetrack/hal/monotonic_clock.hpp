#pragma once
// The real clock: CLOCK_MONOTONIC, which is std::chrono::steady_clock on
// Linux and the clock V4L2 stamps frames with.

#include "firetrack/hal/clock.hpp"

namespace firetrack::hal {

class MonotonicClock final : public Clock {
 public:
  Timestamp now() const override {
    return std::chrono::time_point_cast<Duration>(std::chrono::steady_clock::now());
  }
};

}  // namespace firetrack::hal
