#pragma once
// hal::Clocks for the tests, safe to read from a driver's own thread.
//
// ManualClock stands still until the test advances it: for code that only
// reads the clock (a filter sequencer, a camera), every deadline is then
// exactly where the test puts it.
//
// SkipAheadClock runs with the real monotonic clock, plus however far the
// test has skipped it ahead. For a driver whose thread waits on the OS (a
// poll with a timeout): its waits end as they would, so nothing hangs on a
// clock that stands still, and a test that wants a deadline passed (a lost
// heartbeat, a transition that never completes) skips over it at once
// instead of waiting it out.

#include <atomic>
#include <cstdint>

#include "firetrack/hal/clock.hpp"
#include "firetrack/hal/monotonic_clock.hpp"

namespace firetrack::testing_support {

class ManualClock final : public hal::Clock {
 public:
  hal::Timestamp now() const override { return hal::Timestamp(hal::Duration(now_ns_.load())); }
  void advance(hal::Duration step) { now_ns_ += step.count(); }
  void advance_s(double seconds_value) { advance(hal::from_seconds(seconds_value)); }
  static hal::Timestamp at_s(double seconds_value) {
    return hal::Timestamp(hal::from_seconds(seconds_value));
  }

 private:
  std::atomic<std::int64_t> now_ns_{0};
};

class SkipAheadClock final : public hal::Clock {
 public:
  hal::Timestamp now() const override {
    return hal::monotonic_now() + hal::Duration(skipped_ns_.load());
  }
  void skip(hal::Duration ahead) { skipped_ns_ += ahead.count(); }

 private:
  std::atomic<std::int64_t> skipped_ns_{0};
};

}  // namespace firetrack::testing_support
