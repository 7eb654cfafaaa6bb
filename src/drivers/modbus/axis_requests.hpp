#pragma once
// What the control code last asked of one axis: the mailbox between the
// hal::Axis calls and the bus thread. Each kind keeps only its latest
// request; the bus thread writes whatever differs from what it wrote last.

#include <cstdint>

namespace firetrack::drivers::modbus_detail {

struct MotionRequest {
  enum class Kind { halt, move };
  Kind kind = Kind::halt;
  double target_deg = 0.0;  // move: the target, clamped to the travel
  std::int32_t target_counts = 0;
  std::uint64_t speed_units = 0;

  friend bool operator==(const MotionRequest&, const MotionRequest&) = default;
};

struct AxisRequests {
  bool enabled = false;
  // Bumped by each enable() or disable() that asks for a change, so that an
  // enable after a fault reset is written again.
  std::uint64_t power_generation = 0;
  MotionRequest motion;
  std::uint64_t fault_reset_generation = 0;
};

}  // namespace firetrack::drivers::modbus_detail
