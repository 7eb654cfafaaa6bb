#pragma once
// Now, on the clock every firetrack timestamp uses (CLOCK_MONOTONIC).

#include <chrono>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers::modbus_detail {

inline hal::Timestamp monotonic_now() {
  return std::chrono::time_point_cast<hal::Duration>(std::chrono::steady_clock::now());
}

}  // namespace firetrack::drivers::modbus_detail
