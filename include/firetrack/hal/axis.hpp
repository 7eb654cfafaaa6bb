#pragma once
// One joint of the monitor, in the joint's own angle (degrees; what the
// encoder reads, before any installation zero offset). Commands return at
// once: a driver hands them to its bus thread, the simulator to its model,
// so that the control cycle never waits on a serial link.

#include <string>

#include "firetrack/hal/clock.hpp"

namespace firetrack::hal {

enum class AxisFault {
  none,
  drive_fault,         // the drive reports a fault (over-current, following error, ...)
  communication_lost,  // no answer or heartbeat within its deadline
  limit_reached,       // a limit switch or software limit stopped the axis
};

struct AxisStatus {
  bool enabled = false;       // powered and holding position
  double position_deg = 0.0;  // actual position, joint angle
  double velocity_dps = 0.0;
  double target_deg = 0.0;  // the set-point being followed
  // The last move has finished: at target and no longer moving.
  bool settled = false;
  AxisFault fault = AxisFault::none;
  std::string fault_detail;  // the drive's own code or message, for the record
  Timestamp updated;         // when position_deg was sampled
};

class Axis {
 public:
  virtual ~Axis() = default;
  virtual void enable() = 0;
  virtual void disable() = 0;
  // Moves to `position_deg` at up to `speed_dps` (the drive's acceleration
  // limits apply). A new command replaces the one in progress.
  virtual void move_to(double position_deg, double speed_dps) = 0;
  // Decelerates to standstill and holds.
  virtual void halt() = 0;
  // Clears a latched drive fault, where the cause has gone.
  virtual void reset_fault() = 0;
  virtual AxisStatus status() const = 0;
};

}  // namespace firetrack::hal
