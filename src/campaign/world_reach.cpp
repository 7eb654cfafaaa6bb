#include "firetrack/campaign/world_reach.hpp"

#include <algorithm>
#include <cmath>

#include "firetrack/app/wiring/device_factory.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::campaign {
namespace {

// Joint 2 at and below the horizon lands nearer than above it: the sweep
// starts here (from straight down), deg.
constexpr double kSweepStartDeg = 80.0;
constexpr double kMoveSpeedDps = 30.0;
// Slow enough that every elevation sends out water (a parcel every 20 ms:
// 0.08 degrees apart), deg/s.
constexpr double kSweepSpeedDps = 4.0;
// From the valve opening to a steady jet on the ground: pump run-up, valve
// stroke and the first water's flight, with a margin, s.
constexpr double kSteadyJetS = 10.0;
// After the sweep, the water still in the air, s.
constexpr double kLastFlightS = 10.0;
constexpr double kSampleS = 0.02;

// `angle_deg` moved by whole turns into [min_deg, max_deg] where it fits.
double within_limits(double angle_deg, double min_deg, double max_deg) {
  while (angle_deg > max_deg) angle_deg -= 360.0;
  while (angle_deg < min_deg) angle_deg += 360.0;
  return std::clamp(angle_deg, min_deg, max_deg);
}

}  // namespace

std::optional<double> measure_reach_m(const sim::Scenario& world,
                                      const app::FiretrackConfig& config, double azimuth_deg) {
  sim::Scenario dry = world;
  dry.fires.clear();
  dry.alarms.clear();
  dry.distractors.clear();
  dry.faults.clear();
  // In the mean wind, without its gusts: the farthest landing of a sweep
  // through gusts is the farthest a tailwind gust carried it for a moment,
  // metres beyond where the water comes down on average, so a fire drawn
  // within that reach could lie beyond what any aim holds on it.
  dry.wind.gust_mps = 0.0;
  const sim::SimWiring wiring = app::sim_wiring(config.control);
  sim::SimWorld sim_world(dry, config.robot, wiring);
  hal::Devices& devices = sim_world.devices();
  const geometry::AimLimits& limits = config.limits;
  const double joint1_deg = within_limits(azimuth_deg - config.robot.joint1_zero_offset_deg,
                                          limits.joint1_min_deg, limits.joint1_max_deg);
  const double start_deg = std::clamp(kSweepStartDeg, limits.joint2_min_deg, limits.joint2_max_deg);
  devices.azimuth.enable();
  devices.elevation.enable();
  devices.azimuth.move_to(joint1_deg, kMoveSpeedDps);
  devices.elevation.move_to(start_deg, kMoveSpeedDps);
  // At most half a turn of joint 1 and joint 2's whole range, s.
  const double move_s = (180.0 + 180.0) / kMoveSpeedDps;
  sim_world.advance_to(sim_world.now_s() + move_s);
  devices.pump.write(wiring.pump_active_high);
  devices.valve.write(wiring.valve_active_high);
  sim_world.advance_to(sim_world.now_s() + kSteadyJetS);

  std::optional<double> farthest_m;
  auto sample = [&] {
    const sim::WaterTruth& water = sim_world.water();
    // The footprint's centroid, not the landing point the turbulence moves
    // about it: the reach is where the water comes down, not its wander.
    if (water.landing) {
      farthest_m = std::max(farthest_m.value_or(0.0), water.footprint_centroid_m.norm());
    }
  };
  devices.elevation.move_to(limits.joint2_max_deg, kSweepSpeedDps);
  const double sweep_s = (limits.joint2_max_deg - start_deg) / kSweepSpeedDps + kLastFlightS;
  const double end_s = sim_world.now_s() + sweep_s;
  while (sim_world.now_s() < end_s) {
    sim_world.advance_to(sim_world.now_s() + kSampleS);
    sample();
  }
  return farthest_m;
}

}  // namespace firetrack::campaign
