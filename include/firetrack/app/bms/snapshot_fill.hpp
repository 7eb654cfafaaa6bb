#pragma once
// Fills the BMS status snapshot on the control thread, each cycle: from the
// controller's status and the figures only the daemon knows. Cheap and
// allocation-free; every value that does not fit its register is clamped.

#include <cstdint>

#include "firetrack/app/bms/status_snapshot.hpp"
#include "firetrack/control/controller.hpp"

namespace firetrack::app::bms {

// What the daemon measures around the controller.
struct LoopFigures {
  double cycle_p50_us = 0.0;  // the cycle's work, percentiles and maximum
  double cycle_p99_us = 0.0;
  double cycle_max_us = 0.0;
  std::uint64_t overruns = 0;  // cycles that took longer than their period
  double uptime_s = 0.0;
  std::uint64_t incidents = 0;           // incidents since start (or as recorded)
  std::uint64_t fires_confirmed = 0;     // Controller::fires().size()
  std::uint64_t fires_out = 0;           // of those, verified out
  std::uint64_t fires_out_of_reach = 0;  // of those, marked beyond the jet's reach
  std::uint16_t daemon_warnings = 0;     // DaemonWarning bits
};

// Leaves the command fields alone: the server fills them.
void fill_status_snapshot(const control::ControllerStatus& status, const LoopFigures& figures,
                          StatusSnapshot& snapshot);

// The same, with the fire counts taken from the controller.
void fill_status_snapshot(const control::Controller& controller, LoopFigures figures,
                          StatusSnapshot& snapshot);

}  // namespace firetrack::app::bms
