#pragma once

// What the simulator's device tests share: the paper's roof robot, and a
// world with nothing that moves the water about, so that a test sees the
// physics it is about rather than the noise.

#include <Eigen/Core>

#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack::sim::sim_test {

// The paper's installation: 25 m up, a 0.6 m second link.
inline geometry::RobotGeometry roof_robot() {
  geometry::RobotGeometry geometry;
  geometry.height_m = 25.0;
  geometry.link_m = 0.6;
  return geometry;
}

// The default water, steady and undisturbed: the mean wind only (none by
// default), no gusts or swing, no pulsation, an instant valve, pump and
// flow switch, no wander of the landing point.
inline Scenario still_scenario(const Eigen::Vector2d& wind_mps = Eigen::Vector2d::Zero()) {
  Scenario scenario;
  scenario.wind.mean_mps = {wind_mps.x(), wind_mps.y()};
  scenario.wind.gust_mps = 0.0;
  scenario.wind.direction_swing_deg = 0.0;
  scenario.supply.pulsation = 0.0;
  scenario.supply.valve_stroke_s = 0.0;
  scenario.supply.pump_run_up_s = 0.0;
  scenario.supply.flow_switch_delay_s = 0.0;
  scenario.water.turbulence_m = 0.0;
  return scenario;
}

}  // namespace firetrack::sim::sim_test
