#pragma once
// What the control thread and the bus thread share, under one mutex: the
// latest-command mailbox one way, the status snapshot the other.

#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "firetrack/common/log_throttle.hpp"
#include "firetrack/drivers/cia402/cia402_axis.hpp"
#include "firetrack/drivers/cia402/profile_position.hpp"
#include "firetrack/hal/axis.hpp"

namespace firetrack::drivers {

struct AxisMotionCommand {
  cia402::MotionRequest::Kind kind = cia402::MotionRequest::Kind::hold;
  double position_deg = 0.0;  // move
  double speed_dps = 0.0;     // move
};

struct AxisCommands {
  bool enable_requested = false;
  // Counters, so that the bus thread sees every request even when two come
  // between its cycles.
  std::uint64_t reset_requests = 0;
  std::uint64_t motion_sequence = 0;
  AxisMotionCommand motion;
};

struct AxisShared {
  mutable std::mutex mutex;
  std::condition_variable stop_signal;
  bool stop = false;
  AxisCommands commands;
  hal::AxisStatus status;
  Cia402Diagnostics diagnostics;
  LogThrottle rejected_command_log{std::chrono::seconds(5)};
};

}  // namespace firetrack::drivers
