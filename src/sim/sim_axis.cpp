#include <algorithm>
#include <cmath>
#include <numbers>

#include "firetrack/sim/sim_devices.hpp"

namespace firetrack::sim {
namespace {

// The drive reports its move done once the motor is this close to the end
// of the profile (in encoder steps) and this slow: a drive's position window.
constexpr double kSettleWindowSteps = 2.0;
constexpr double kSettleSpeedDps = 0.05;
// Closer and slower than this to a profile at rest, the motor stands still
// on it (static friction), instead of creeping toward it for ever.
constexpr double kStandstillDeg = 1e-7;
constexpr double kStandstillDps = 1e-5;
// A step this short is a rounding remainder of the world's clock (some
// steps end 1e-12 s past the last), not a time to measure a speed over:
// the gear's give, which steps with the jet's torque, read over it as
// 10^6 deg/s on a nozzle at rest. Its travel goes into the next step's.
constexpr double kClockRemainderS = 1e-9;

}  // namespace

SimAxis::SimAxis(const AxisLimits& limits, double start_deg)
    : limits_(limits),
      profile_deg_(start_deg),
      target_deg_(start_deg),
      motor_deg_(start_deg),
      gear_deg_(start_deg),
      joint_deg_(start_deg),
      noise_random_(limits.noise_seed) {}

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
  const double read_deg = motor_deg_ + encoder_noise_now_deg_;
  status.position_deg =
      resolution > 0.0 ? std::round(read_deg / resolution) * resolution : read_deg;
  status.velocity_dps = motor_velocity_dps_;
  status.target_deg = mode_ == Mode::position ? target_deg_ : profile_deg_;
  const bool profile_done =
      profile_velocity_dps_ == 0.0 &&
      (mode_ != Mode::position || std::abs(profile_deg_ - target_deg_) < 1e-6);
  status.settled = profile_done &&
                   std::abs(motor_deg_ - profile_deg_) <= kSettleWindowSteps * resolution &&
                   std::abs(motor_velocity_dps_) < kSettleSpeedDps;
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
  const double profile_before_deg = profile_deg_;
  const double profile_velocity_before_dps = profile_velocity_dps_;
  advance_profile(dt_s);
  follow_profile(dt_s, profile_before_deg, profile_velocity_before_dps);
  move_joint(dt_s);
  if (limits_.encoder_noise_deg > 0.0) {
    encoder_noise_now_deg_ =
        std::normal_distribution<double>(0.0, limits_.encoder_noise_deg)(noise_random_);
  }
}

// The move's trapezoidal profile: within the speed and acceleration limits,
// arriving at the target without overshoot; a stop brakes at the limit.
void SimAxis::advance_profile(double dt_s) {
  const bool stop = !enabled_ || mode_ == Mode::halt || quick_stopped_ || drive_faulted_;
  const double accel = limits_.max_acceleration_dps2;
  double wanted_dps = 0.0;
  if (!stop && mode_ == Mode::position) {
    const double remaining = target_deg_ - profile_deg_;
    // The fastest speed from which the axis can still stop at the target.
    const double stopping_dps = std::sqrt(2.0 * accel * std::abs(remaining));
    wanted_dps = std::copysign(std::min(speed_dps_, stopping_dps), remaining);
    if (std::abs(remaining) < 1e-6) wanted_dps = 0.0;
  }
  const double change = std::clamp(wanted_dps - profile_velocity_dps_, -accel * dt_s, accel * dt_s);
  profile_velocity_dps_ += change;
  double next = profile_deg_ + profile_velocity_dps_ * dt_s;
  if (!stop && mode_ == Mode::position) {
    // Never overshoot: arrive and stop.
    const double remaining = target_deg_ - profile_deg_;
    if ((next - target_deg_) * remaining >= 0.0 ||
        (std::abs(remaining) < accel * dt_s * dt_s &&
         std::abs(profile_velocity_dps_) < accel * dt_s)) {
      next = target_deg_;
      profile_velocity_dps_ = 0.0;
    }
  }
  if (next < limits_.min_deg || next > limits_.max_deg) {
    next = std::clamp(next, limits_.min_deg, limits_.max_deg);
    profile_velocity_dps_ = 0.0;
  }
  if (std::abs(profile_velocity_dps_) < 1e-9) profile_velocity_dps_ = 0.0;
  profile_deg_ = next;
}

// The position loop, with velocity feed-forward: the motor's error e
// against the profile r obeys e'' + 2 w e' + w^2 e = -r'', solved exactly
// over the step (r a parabola through where the profile was and is, with
// the acceleration of the step), so that any step, however long, is stable.
void SimAxis::follow_profile(double dt_s, double profile_before_deg,
                             double profile_velocity_before_dps) {
  const double omega = 2.0 * std::numbers::pi * limits_.position_bandwidth_hz;
  if (!(omega > 0.0)) {
    motor_deg_ = profile_deg_;
    motor_velocity_dps_ = profile_velocity_dps_;
    return;
  }
  if (!(dt_s > 0.0)) return;
  const double acceleration_dps2 = (profile_velocity_dps_ - profile_velocity_before_dps) / dt_s;
  // The parabola's speed at the step's start and end: it must also meet the
  // profile's position at the end.
  const double mean_dps = (profile_deg_ - profile_before_deg) / dt_s;
  const double start_dps = mean_dps - 0.5 * acceleration_dps2 * dt_s;
  const double end_dps = mean_dps + 0.5 * acceleration_dps2 * dt_s;
  const double error_deg = motor_deg_ - profile_before_deg;
  const double error_rate_dps = motor_velocity_dps_ - start_dps;
  const double steady_deg = -acceleration_dps2 / (omega * omega);
  const double u0 = error_deg - steady_deg;
  const double b = error_rate_dps + omega * u0;
  const double decay = std::exp(-omega * dt_s);
  double error_after_deg = steady_deg + (u0 + b * dt_s) * decay;
  double error_rate_after_dps = (error_rate_dps - omega * b * dt_s) * decay;
  const bool profile_at_rest = profile_velocity_dps_ == 0.0 && end_dps == 0.0;
  if (profile_at_rest && std::abs(error_after_deg) < kStandstillDeg &&
      std::abs(error_rate_after_dps) < kStandstillDps) {
    error_after_deg = 0.0;
    error_rate_after_dps = 0.0;
  }
  motor_deg_ = profile_deg_ + error_after_deg;
  motor_velocity_dps_ = end_dps + error_rate_after_dps;
  if (motor_deg_ < limits_.min_deg || motor_deg_ > limits_.max_deg) {
    motor_deg_ = std::clamp(motor_deg_, limits_.min_deg, limits_.max_deg);
    motor_velocity_dps_ = 0.0;
  }
}

// The joint behind the gear: the gear's output stays where it is until a
// flank of the play pushes it, or a torque holds it against one; the gear
// train then gives by torque / stiffness.
void SimAxis::move_joint(double dt_s) {
  const double half_play_deg = 0.5 * std::max(limits_.backlash_deg, 0.0);
  if (load_torque_nm_ != 0.0) {
    gear_deg_ = motor_deg_ + std::copysign(half_play_deg, load_torque_nm_);
  } else {
    gear_deg_ = std::clamp(gear_deg_, motor_deg_ - half_play_deg, motor_deg_ + half_play_deg);
  }
  const double give_deg =
      limits_.stiffness_nm_per_deg > 0.0 ? load_torque_nm_ / limits_.stiffness_nm_per_deg : 0.0;
  const double joint_deg = std::clamp(gear_deg_ + give_deg, limits_.min_deg, limits_.max_deg);
  speed_window_deg_ += joint_deg - joint_deg_;
  speed_window_s_ += dt_s;
  joint_deg_ = joint_deg;
  if (speed_window_s_ < kClockRemainderS) return;
  joint_velocity_dps_ = speed_window_deg_ / speed_window_s_;
  if (std::abs(joint_velocity_dps_) < 1e-9) joint_velocity_dps_ = 0.0;
  speed_window_deg_ = 0.0;
  speed_window_s_ = 0.0;
}

}  // namespace firetrack::sim
