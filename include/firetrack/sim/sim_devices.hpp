#pragma once
// Simulated devices behind the hal/ interfaces, with the faults the
// supervisor must handle injectable the way real parts fail.

#include <cstdint>
#include <optional>
#include <random>

#include "firetrack/hal/axis.hpp"
#include "firetrack/hal/digital_io.hpp"
#include "firetrack/hal/filter_switch.hpp"

namespace firetrack::sim {

struct AxisLimits {
  double max_speed_dps = 30.0;
  double max_acceleration_dps2 = 60.0;
  double min_deg = -180.0;
  double max_deg = 180.0;
  double encoder_resolution_deg = 0.001;
  // A drive whose heartbeat stops is reported lost after this long; the
  // drive itself quick-stops when it hears nothing from the controller.
  double heartbeat_timeout_s = 0.1;
  // The drive's position loop: the motor follows the move's profile as a
  // critically damped loop of this bandwidth, so that it lags by
  // a / (2 pi f)^2 while the profile accelerates by a, and overshoots as
  // much as it brakes; 0: exactly on the profile.
  double position_bandwidth_hz = 5.0;
  // Play in the gear between the motor (where the encoder is) and the joint.
  double backlash_deg = 0.03;
  // The gear train's stiffness against a torque on the joint (the jet's
  // reaction), which also presses the joint against one flank of the play.
  double stiffness_nm_per_deg = 1000.0;
  // Standard deviation of the encoder's reading before its rounding to the
  // resolution, drawn afresh each step; seeded.
  double encoder_noise_deg = 0.001;
  std::uint64_t noise_seed = 1;
};

// A servo axis in profile-position mode: trapezoidal moves within its
// speed and acceleration limits followed by a position loop of finite
// bandwidth, the joint behind a gear with play and finite stiffness, an
// encoder on the motor of finite resolution and some noise. The controller
// reads the motor; the joint is what points the nozzle and the camera.
class SimAxis final : public hal::Axis {
 public:
  SimAxis(const AxisLimits& limits, double start_deg);

  void enable() override;
  void disable() override;
  void move_to(double position_deg, double speed_dps) override;
  void halt() override;
  void reset_fault() override;
  hal::AxisStatus status() const override;

  // Simulation.
  void advance(hal::Timestamp now, double dt_s);
  void set_communication_lost(bool lost, hal::Timestamp now);
  // The drive's own fault (an overcurrent, a following error): it stops and
  // reports it until the cause is gone and the fault is reset.
  void set_drive_fault(bool active);
  // A torque on the joint from outside (the jet's reaction), N m, positive
  // toward increasing angle; it takes effect at the next step.
  void set_load_torque(double torque_nm) { load_torque_nm_ = torque_nm; }
  // The joint's true angle and speed, as the nozzle and camera have them.
  double true_position_deg() const { return joint_deg_; }
  double true_velocity_dps() const { return joint_velocity_dps_; }
  // The motor's, where the encoder reads (without its noise and rounding).
  double motor_position_deg() const { return motor_deg_; }
  // The controller's last command was a halt (or the axis is disabled).
  // Commanded to stop, disabled, or quick-stopped by the drive itself after
  // losing its master (CiA 402 abort connection).
  bool halted() const {
    return mode_ == Mode::halt || !enabled_ || quick_stopped_ || drive_faulted_;
  }

 private:
  enum class Mode { halt, position };
  void advance_profile(double dt_s);
  void follow_profile(double dt_s, double profile_before_deg, double profile_velocity_before_dps);
  void move_joint(double dt_s);

  AxisLimits limits_;
  bool enabled_ = false;
  Mode mode_ = Mode::halt;
  // The drive's profile: where the move says the motor should be now.
  double profile_deg_;
  double profile_velocity_dps_ = 0.0;
  double target_deg_;
  double speed_dps_ = 0.0;
  // The motor, following the profile through the position loop.
  double motor_deg_;
  double motor_velocity_dps_ = 0.0;
  // The gear's output side within the play, and the joint after the gear's
  // give under the load torque.
  double gear_deg_;
  double joint_deg_;
  double joint_velocity_dps_ = 0.0;
  // The joint's travel and time since its speed was last measured.
  double speed_window_deg_ = 0.0;
  double speed_window_s_ = 0.0;
  double load_torque_nm_ = 0.0;
  std::mt19937_64 noise_random_;
  double encoder_noise_now_deg_ = 0.0;
  bool communication_lost_ = false;
  hal::Timestamp lost_since_;
  bool quick_stopped_ = false;
  bool drive_fault_cause_ = false;
  bool drive_faulted_ = false;  // latched until reset_fault with the cause gone
  hal::Timestamp now_;
  hal::AxisStatus frozen_;  // what the controller last heard while communication is lost
};

// The filter's mechanism: a move takes travel_s; jammed, it does not leave
// its position at the next request.
class SimFilter final : public hal::FilterSwitch {
 public:
  SimFilter(double travel_s, hal::FilterPosition start);
  void request(hal::FilterPosition position) override;
  hal::FilterStatus status() const override { return status_; }

  void advance(hal::Timestamp now);
  void set_jammed(bool jammed) { jammed_ = jammed; }
  // Progress of the current move, 0..1 (1 when at rest).
  double progress() const;
  hal::FilterPosition moving_to() const { return target_; }
  double travel_s() const { return travel_s_; }

 private:
  double travel_s_;
  bool jammed_ = false;
  hal::FilterStatus status_;
  hal::FilterPosition target_;
  hal::Timestamp move_started_;
  hal::Timestamp now_;
  bool request_pending_ = false;
};

class SimDigitalIn final : public hal::DigitalIn {
 public:
  hal::InputReading read() const override { return reading; }
  hal::InputReading reading;
};

class SimDigitalOut final : public hal::DigitalOut {
 public:
  bool write(bool level_high) override {
    if (failing) return false;
    high = level_high;
    return true;
  }
  bool high = false;
  bool failing = false;
};

}  // namespace firetrack::sim
