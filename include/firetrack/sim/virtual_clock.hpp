#pragma once
// The simulator's clock: time moves only when the simulation advances it,
// so an incident runs as fast as the machine allows and identically every
// time.

#include "firetrack/hal/clock.hpp"

namespace firetrack::sim {

class VirtualClock final : public hal::Clock {
 public:
  hal::Timestamp now() const override { return now_; }
  void set(hal::Timestamp now) { now_ = now; }

 private:
  hal::Timestamp now_{};
};

}  // namespace firetrack::sim
