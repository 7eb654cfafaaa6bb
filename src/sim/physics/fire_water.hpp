#pragma once
// The water the fires get: where the jet comes down now and how much falls
// on each square metre there. The one place that turns the water's truth
// into an application rate, so that a richer footprint (spread along and
// across the range, a density that falls off) changes only this.

#include <Eigen/Core>

#include "firetrack/sim/sim_world.hpp"

namespace firetrack::sim::physics {

struct WaterFootprint {
  bool landing = false;  // water reaches the ground now
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;  // a disc, the water spread evenly over it
  double flow_lpm = 0.0;  // what lands, litres per minute
};

// The footprint of the water landing now.
WaterFootprint footprint_of(const WaterTruth& water);

// Litres per square metre and minute falling at a ground point.
double application_rate_lpm_per_m2(const WaterFootprint& footprint, const Eigen::Vector2d& point_m);

// The nozzle's flow at a pressure, L/min, until the water supply's own model
// gives it: a 25 mm smooth bore of discharge coefficient 0.97 (about
// 1140 L/min, 19 L/s, at 0.8 MPa: a large-space monitor's class).
double nozzle_flow_lpm(double pressure_mpa);

}  // namespace firetrack::sim::physics
