#pragma once
// How far the world's own jet reaches: measured in the simulated world
// itself, whatever its physics, by opening the valve and sweeping joint 2
// up through its range, never from the controller's jet model.

#include <optional>

#include "firetrack/app/config/config.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack::campaign {

// The farthest ground range, m, the water of `world` (its robot, water and
// mean wind, its gusts left out; its fires, alarms and faults too) lands at
// with joint 1
// aimed at `azimuth_deg` (the geometric azimuth, atan2(y, x)) and joint 2
// anywhere within the configuration's limits above 80 degrees (the far
// side of the horizon, where the farthest landing lies). Nullopt where no
// water lands at all.
std::optional<double> measure_reach_m(const sim::Scenario& world,
                                      const app::FiretrackConfig& config, double azimuth_deg);

}  // namespace firetrack::campaign
