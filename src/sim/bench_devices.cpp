#include "firetrack/sim/bench_devices.hpp"

#include <algorithm>

namespace firetrack::sim {
namespace {

// The simulated axes' own step: short enough for their trapezoidal moves.
constexpr double kStepS = 0.002;
// A longer gap (the bench paused in a debugger) is not replayed step by
// step: the rest of it is one step, which an axis at rest takes unharmed.
constexpr double kLongestCatchUpS = 5.0;

}  // namespace

BenchAxis::BenchAxis(const AxisLimits& limits, double start_deg, const hal::Clock& clock)
    : axis_(limits, start_deg), clock_(clock), advanced_to_(clock.now()) {
  axis_.advance(advanced_to_, 0.0);
}

void BenchAxis::catch_up() const {
  const hal::Timestamp now = clock_.now();
  double left_s = hal::seconds(now - advanced_to_);
  if (left_s <= 0.0) return;
  double replayed_s = 0.0;
  while (left_s > 0.0) {
    const double dt_s = replayed_s >= kLongestCatchUpS ? left_s : std::min(kStepS, left_s);
    advanced_to_ += hal::from_seconds(dt_s);
    axis_.advance(advanced_to_, dt_s);
    left_s -= dt_s;
    replayed_s += dt_s;
  }
  advanced_to_ = now;
}

void BenchAxis::enable() {
  catch_up();
  axis_.enable();
}
void BenchAxis::disable() {
  catch_up();
  axis_.disable();
}
void BenchAxis::move_to(double position_deg, double speed_dps) {
  catch_up();
  axis_.move_to(position_deg, speed_dps);
}
void BenchAxis::halt() {
  catch_up();
  axis_.halt();
}
void BenchAxis::reset_fault() {
  catch_up();
  axis_.reset_fault();
}
hal::AxisStatus BenchAxis::status() const {
  catch_up();
  return axis_.status();
}

BenchFilter::BenchFilter(double travel_s, const hal::Clock& clock)
    : filter_(travel_s, hal::FilterPosition::unknown), clock_(clock) {
  filter_.advance(clock_.now());
}

void BenchFilter::request(hal::FilterPosition position) {
  filter_.advance(clock_.now());
  filter_.request(position);
  filter_.advance(clock_.now());
}

hal::FilterStatus BenchFilter::status() const {
  filter_.advance(clock_.now());
  return filter_.status();
}

BenchFlowSwitch::BenchFlowSwitch(const SimDigitalOut& valve, Wiring wiring, double fill_s,
                                 const hal::Clock& clock)
    : valve_(valve), wiring_(wiring), fill_s_(fill_s), clock_(clock) {}

hal::InputReading BenchFlowSwitch::read() const {
  const hal::Timestamp now = clock_.now();
  const bool open = valve_.high == wiring_.valve_active_high;
  if (open && !was_open_) opened_at_ = now;
  was_open_ = open;
  const bool flowing = open && now - opened_at_ >= hal::from_seconds(fill_s_);
  hal::InputReading reading;
  reading.high = flowing == wiring_.flow_active_high;
  return reading;
}

}  // namespace firetrack::sim
