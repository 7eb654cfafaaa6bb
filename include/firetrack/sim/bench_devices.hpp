#pragma once
// Simulated devices for a bench that mixes real and simulated parts (a real
// camera with simulated axes, say): without a simulated world around them,
// each runs by itself on the clock it is given (the real one on a bench),
// caught up whenever it is used. They are used from the control thread only.

#include "firetrack/hal/axis.hpp"
#include "firetrack/hal/clock.hpp"
#include "firetrack/hal/digital_io.hpp"
#include "firetrack/hal/filter_switch.hpp"
#include "firetrack/sim/sim_devices.hpp"

namespace firetrack::sim {

class BenchAxis final : public hal::Axis {
 public:
  BenchAxis(const AxisLimits& limits, double start_deg, const hal::Clock& clock);

  void enable() override;
  void disable() override;
  void move_to(double position_deg, double speed_dps) override;
  void halt() override;
  void reset_fault() override;
  hal::AxisStatus status() const override;

 private:
  void catch_up() const;
  mutable SimAxis axis_;
  const hal::Clock& clock_;
  mutable hal::Timestamp advanced_to_;
};

class BenchFilter final : public hal::FilterSwitch {
 public:
  BenchFilter(double travel_s, const hal::Clock& clock);
  void request(hal::FilterPosition position) override;
  hal::FilterStatus status() const override;

 private:
  mutable SimFilter filter_;
  const hal::Clock& clock_;
};

// An input held at one level (an alarm line not wired on the bench, an
// e-stop circuit that is healthy).
class BenchInput final : public hal::DigitalIn {
 public:
  explicit BenchInput(bool high) { reading_.high = high; }
  hal::InputReading read() const override { return reading_; }

 private:
  hal::InputReading reading_;
};

// The water-flow switch of a bench without water: it follows the valve
// output, as if the pipe filled in fill_s once the valve opened.
class BenchFlowSwitch final : public hal::DigitalIn {
 public:
  struct Wiring {
    bool valve_active_high = true;
    bool flow_active_high = true;
  };
  BenchFlowSwitch(const SimDigitalOut& valve, Wiring wiring, double fill_s,
                  const hal::Clock& clock);
  hal::InputReading read() const override;

 private:
  const SimDigitalOut& valve_;
  Wiring wiring_;
  double fill_s_;
  const hal::Clock& clock_;
  mutable bool was_open_ = false;
  mutable hal::Timestamp opened_at_;
};

}  // namespace firetrack::sim
