#pragma once
// The paper's scan patterns (its Fig 2): one horizontal sweep at a fixed
// elevation when the camera's ground footprint covers the monitoring
// radius, otherwise rings from the inside out, each at its own elevation.

#include <string>
#include <vector>

#include "firetrack/common/expected.hpp"
#include "firetrack/control/control_config.hpp"
#include "firetrack/geometry/aim_solver.hpp"
#include "firetrack/geometry/localisation.hpp"

namespace firetrack::control {

struct ScanRing {
  double theta2_joint_deg = 0.0;  // joint 2 while sweeping this ring
  double near_range_m = 0.0;      // ground covered along the image's centre column
  double far_range_m = 0.0;
  // Joint 1 speed such that every ground point of the ring stays in view
  // for ScanConfig::frames_in_view frames.
  double sweep_speed_dps = 0.0;
};

struct ScanPlan {
  std::vector<ScanRing> rings;  // inner first
  double azimuth_min_deg = -180.0;
  double azimuth_max_deg = 180.0;
};

Expected<ScanPlan, std::string> plan_scan(const geometry::GroundLocaliser& localiser,
                                          const geometry::AimLimits& limits,
                                          const ScanConfig& config, double frame_rate_hz);

}  // namespace firetrack::control
