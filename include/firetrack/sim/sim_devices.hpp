#pragma once
// Simulated devices behind the hal/ interfaces, with the faults the
// supervisor must handle injectable the way real parts fail.

#include <optional>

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
};

// A servo axis in profile-position mode: trapezoidal moves within its
// speed and acceleration limits, an encoder of finite resolution.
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
  double true_position_deg() const { return position_deg_; }
  double true_velocity_dps() const { return velocity_dps_; }
  // The controller's last command was a halt (or the axis is disabled).
  // Commanded to stop, disabled, or quick-stopped by the drive itself after
  // losing its master (CiA 402 abort connection).
  bool halted() const {
    return mode_ == Mode::halt || !enabled_ || quick_stopped_ || drive_faulted_;
  }

 private:
  enum class Mode { halt, position };
  AxisLimits limits_;
  bool enabled_ = false;
  Mode mode_ = Mode::halt;
  double position_deg_;
  double velocity_dps_ = 0.0;
  double target_deg_;
  double speed_dps_ = 0.0;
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
