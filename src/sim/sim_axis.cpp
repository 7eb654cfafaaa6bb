#include <algorithm>
#include <cmath>

#include "firetrack/sim/sim_devices.hpp"

namespace firetrack::sim {

SimAxis::SimAxis(const AxisLimits& limits, double start_deg)
    : limits_(limits), position_deg_(start_deg), target_deg_(start_deg) {}

void SimAxis::enable() {
  if (!communication_lost_) enabled_ = true;
}

void SimAxis::disable() {
  if (communication_lost_) return;
  enabled_ = false;
  mode_ = Mode::halt;
}

void SimAxis::move_to(double position_deg, double speed_dps) {
  if (communication_lost_ || !enabled_ || drive_faulted_) return;
  mode_ = Mode::position;
  target_deg_ = std::clamp(position_deg, limits_.min_deg, limits_.max_deg);
  speed_dps_ = std::clamp(std::abs(speed_dps), 0.0, limits_.max_speed_dps);
}

void SimAxis::halt() {
  if (communication_lost_) return;
  mode_ = Mode::halt;
}

void SimAxis::reset_fault() {
  if (communication_lost_) return;
  if (!drive_fault_cause_) drive_faulted_ = false;
}

void SimAxis::set_drive_fault(bool active) {
  drive_fault_cause_ = active;
  if (active) drive_faulted_ = true;
}

hal::AxisStatus SimAxis::status() const {
  if (communication_lost_) {
    hal::AxisStatus stale = frozen_;
    if (now_ - lost_since_ >= hal::from_seconds(limits_.heartbeat_timeout_s)) {
      stale.fault = hal::AxisFault::communication_lost;
      stale.fault_detail = "no heartbeat from the drive";
    }
    return stale;
  }
  hal::AxisStatus status;
  status.enabled = enabled_;
  const double resolution = limits_.encoder_resolution_deg;
  status.position_deg =
      resolution > 0.0 ? std::round(position_deg_ / resolution) * resolution : position_deg_;
  status.velocity_dps = velocity_dps_;
  status.target_deg = mode_ == Mode::position ? target_deg_ : position_deg_;
  status.settled = velocity_dps_ == 0.0 &&
                   (mode_ != Mode::position || std::abs(position_deg_ - target_deg_) < 1e-6);
  status.updated = now_;
  if (drive_faulted_) {
    status.fault = hal::AxisFault::drive_fault;
    status.fault_detail = "the drive reports a fault";
  }
  return status;
}

void SimAxis::set_communication_lost(bool lost, hal::Timestamp now) {
  if (lost && !communication_lost_) {
    frozen_ = status();
    lost_since_ = now;
  }
  communication_lost_ = lost;
}

void SimAxis::advance(hal::Timestamp now, double dt_s) {
  now_ = now;
  // A drive that has lost its master quick-stops (CiA 402 abort connection).
  quick_stopped_ =
      communication_lost_ && now - lost_since_ >= hal::from_seconds(limits_.heartbeat_timeout_s);
  // A drive that stopped on its own forgets the move it was on: back in
  // touch, or its fault reset, it holds until commanded again.
  if (quick_stopped_ || drive_faulted_) mode_ = Mode::halt;
  const bool stop = !enabled_ || mode_ == Mode::halt || quick_stopped_ || drive_faulted_;
  const double accel = limits_.max_acceleration_dps2;
  double wanted_dps = 0.0;
  if (!stop && mode_ == Mode::position) {
    const double remaining = target_deg_ - position_deg_;
    // The fastest speed from which the axis can still stop at the target.
    const double stopping_dps = std::sqrt(2.0 * accel * std::abs(remaining));
    wanted_dps = std::copysign(std::min(speed_dps_, stopping_dps), remaining);
    if (std::abs(remaining) < 1e-6) wanted_dps = 0.0;
  }
  const double change = std::clamp(wanted_dps - velocity_dps_, -accel * dt_s, accel * dt_s);
  velocity_dps_ += change;
  double next = position_deg_ + velocity_dps_ * dt_s;
  if (!stop && mode_ == Mode::position) {
    // Never overshoot: arrive and stop.
    const double remaining = target_deg_ - position_deg_;
    if ((next - target_deg_) * remaining >= 0.0 ||
        (std::abs(remaining) < accel * dt_s * dt_s && std::abs(velocity_dps_) < accel * dt_s)) {
      next = target_deg_;
      velocity_dps_ = 0.0;
    }
  }
  if (next < limits_.min_deg || next > limits_.max_deg) {
    next = std::clamp(next, limits_.min_deg, limits_.max_deg);
    velocity_dps_ = 0.0;
  }
  if (std::abs(velocity_dps_) < 1e-9) velocity_dps_ = 0.0;
  position_deg_ = next;
}

}  // namespace firetrack::sim
