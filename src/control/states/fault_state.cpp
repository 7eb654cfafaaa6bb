// Fault: the configured safe state for its cause, held until a reset finds
// every cause gone (docs/fault-matrix.md).

#include <algorithm>
#include <cmath>

#include "firetrack/control/states.hpp"

namespace firetrack::control {
namespace {

// A reset sends the drives a fault reset, which their drivers carry out on
// threads of their own (a CiA 402 node may be set up afresh): this long the
// reset waits for them to report healthy before it lapses.
constexpr double kAxisResetWaitS = 3.0;

}  // namespace

void FaultState::enter(MissionContext& mission, hal::Timestamp now) {
  mission.status.fault = cause_;
  const SafeState safe_state = safe_state_for(mission.config.faults, cause_);
  if (safe_state == SafeState::keep_water && mission.status.valve_open && mission.water.confirmed) {
    // Fail-operational: the aim holds, the water stays on the fire.
    mission.halt_axes();
    kept_water_until_ = now + hal::from_seconds(mission.config.faults.fail_operational_max_s);
    mission.status.water_kept_in_fault = true;
    mission.write_outputs();
    return;
  }
  mission.enter_safe_state();
  disable_axes_when_halted_ = safe_state == SafeState::stop_and_disable;
}

void FaultState::exit(MissionContext& mission, TransitionReason, const std::string&) {
  // Whatever comes next closes the water (idle and maintenance both enter
  // the safe state): the kept water ends with the fault.
  mission.status.water_kept_in_fault = false;
}

std::optional<Next> FaultState::step(MissionContext& mission, const Cycle& cycle) {
  const hal::Timestamp now = cycle.now;
  const FaultConfig& config = mission.config.faults;
  const std::span<const ActiveFault> faults = cycle.faults;
  if (kept_water_until_) {
    // Any fault not configured to keep the water, the time running out or
    // the alarm clearing closes it.
    bool close = now >= *kept_water_until_ || !mission.status.alarm;
    for (const ActiveFault& fault : faults) {
      close |= safe_state_for(config, fault.reason) != SafeState::keep_water;
    }
    if (close) {
      kept_water_until_.reset();
      mission.status.water_kept_in_fault = false;
      mission.stop_water();
      mission.water.valve_opened_at.reset();
      mission.write_outputs();
    }
  }
  for (const ActiveFault& fault : faults) {
    if (safe_state_for(config, fault.reason) == SafeState::stop_and_disable) {
      disable_axes_when_halted_ = true;
    }
  }
  if (disable_axes_when_halted_ && std::abs(mission.read.azimuth.velocity_dps) < 0.01 &&
      std::abs(mission.read.elevation.velocity_dps) < 0.01) {
    mission.devices.azimuth.disable();
    mission.devices.elevation.disable();
    disable_axes_when_halted_ = false;
  }
  const auto any_fault = [&](auto is_one) {
    return std::any_of(faults.begin(), faults.end(), is_one);
  };
  const bool reset_requested = mission.requests.reset;
  if (reset_requested && any_fault([](const ActiveFault& fault) {
        return fault.reason == TransitionReason::axis_fault ||
               fault.reason == TransitionReason::axis_communication_lost;
      })) {
    // A drive's latched fault (and on CiA 402 a lost link) goes only with a
    // fault reset: send it now and wait for the drives to report healthy.
    mission.devices.azimuth.reset_fault();
    mission.devices.elevation.reset_fault();
    axis_reset_until_ = now + hal::from_seconds(kAxisResetWaitS);
  }
  if (axis_reset_until_ && now > *axis_reset_until_) axis_reset_until_.reset();
  if (!reset_requested && !axis_reset_until_) return std::nullopt;
  // Some causes only show whether they have cleared when tried again: a
  // reset retries the filter's move and reopens a camera that failed or
  // stalled; one still broken is a fault again within its deadline.
  const bool camera_at_fault = any_fault([](const ActiveFault& fault) {
    return fault.reason == TransitionReason::camera_failed ||
           fault.reason == TransitionReason::camera_stall;
  });
  const bool camera_reopened =
      reset_requested && camera_at_fault && mission.devices.camera.reopen();
  // The stall deadline runs from now: a reopened camera needs a frame's
  // time to deliver (also while the reset still waits for the drives).
  if (camera_reopened) mission.last_frame_at = now;
  const bool cleared = std::all_of(faults.begin(), faults.end(), [&](const ActiveFault& fault) {
    return fault.reason == TransitionReason::filter_not_in_position ||
           (camera_reopened && (fault.reason == TransitionReason::camera_failed ||
                                fault.reason == TransitionReason::camera_stall));
  });
  if (!cleared) return std::nullopt;
  mission.devices.azimuth.reset_fault();
  mission.devices.elevation.reset_fault();
  mission.devices.azimuth.enable();
  mission.devices.elevation.enable();
  mission.request_filter(hal::FilterPosition::ir_in, now, true);
  // The camera's stall deadline runs from now: a reopened camera needs a
  // frame's time to deliver.
  mission.last_frame_at = now;
  axis_reset_until_.reset();
  mission.status.fault.reset();
  kept_water_until_.reset();
  mission.status.water_kept_in_fault = false;
  disable_axes_when_halted_ = false;
  return Next{IdleState(), TransitionReason::reset, {}};
}

}  // namespace firetrack::control
