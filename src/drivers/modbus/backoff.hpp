#pragma once
// A wait that doubles from min to max each time it is used, until reset:
// how long to leave a dead port or a silent drive before asking again.

#include <algorithm>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers::modbus_detail {

class Backoff {
 public:
  Backoff(hal::Duration min, hal::Duration max) : min_(min), max_(std::max(min, max)), next_(min) {}

  hal::Duration next() {
    const hal::Duration wait = next_;
    next_ = std::min(max_, next_ * 2);
    return wait;
  }
  void reset() { next_ = min_; }

 private:
  hal::Duration min_;
  hal::Duration max_;
  hal::Duration next_;
};

}  // namespace firetrack::drivers::modbus_detail
