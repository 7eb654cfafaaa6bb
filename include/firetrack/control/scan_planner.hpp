#pragma once
// The paper's scan patterns (its Fig 2): one horizontal sweep at a fixed
// elevation when the camera's ground footprint covers the monitoring
// radius, otherwise rings, each at its own elevation, swept inner first as
// the paper does or outer first (ScanConfig::order).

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
  // Where joint 1 turns back: the sector's ends moved in (or out) so that
  // the ground at the sector's edge is still in view for the dwell, and no
  // further (within joint 1's limits).
  double sweep_min_deg = -180.0;
  double sweep_max_deg = 180.0;
};

struct ScanPlan {
  std::vector<ScanRing> rings;  // inner first
  // Indices into rings in the order they are swept.
  std::vector<std::size_t> sweep_order;
  double azimuth_min_deg = -180.0;
  double azimuth_max_deg = 180.0;

  // The ring swept `turn`-th in a round of the scan.
  const ScanRing& ring_in_turn(std::size_t turn) const { return rings[sweep_order[turn]]; }
};

Expected<ScanPlan, std::string> plan_scan(const geometry::GroundLocaliser& localiser,
                                          const geometry::AimLimits& limits,
                                          const ScanConfig& config, double frame_rate_hz);

}  // namespace firetrack::control
