#include "firetrack/control/scan_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "firetrack/geometry/angles.hpp"

namespace firetrack::control {
namespace {

constexpr int kMaxRings = 6;
constexpr int kBisectionSteps = 40;

struct Coverage {
  double near_m = 0.0;  // signed, along the camera's azimuth: negative is behind the robot
  double far_m = std::numeric_limits<double>::infinity();
};

// Ground covered along the image's centre column with joint 1 at 0.
std::optional<Coverage> coverage_at(const geometry::GroundLocaliser& localiser,
                                    double theta2_joint_deg) {
  const geometry::CameraIntrinsics& camera = localiser.camera().intrinsics();
  const geometry::JointAngles joints{0.0, theta2_joint_deg};
  const geometry::RobotKinematics& kinematics = localiser.kinematics();
  const double azimuth_rad =
      geometry::radians_from_degrees(kinematics.geometric_from_joint(joints).theta1_deg);
  const Eigen::Vector2d along{std::cos(azimuth_rad), std::sin(azimuth_rad)};
  const double centre_u = 0.5 * (camera.width_px - 1);
  const auto bottom = localiser.ground_from_pixel({centre_u, camera.height_px - 1.0}, joints);
  if (!bottom) return std::nullopt;
  Coverage coverage;
  coverage.near_m = bottom->dot(along);
  if (const auto top = localiser.ground_from_pixel({centre_u, 0.0}, joints)) {
    coverage.far_m = top->dot(along);
  }
  return coverage;
}

// How far joint 1 turns while a ground point at `range_m` stays in view,
// degrees: the camera swept past a point at azimuth 0 in small steps.
double azimuth_extent_deg(const geometry::GroundLocaliser& localiser, double theta2_joint_deg,
                          double range_m) {
  constexpr double kStepDeg = 0.25;
  int seen = 0;
  for (double theta1 = -180.0; theta1 < 180.0; theta1 += kStepDeg) {
    if (localiser.pixel_from_ground({range_m, 0.0}, {theta1, theta2_joint_deg})) ++seen;
  }
  return seen * kStepDeg;
}

// The narrowest extent over the ranges this ring is responsible for.
double narrowest_extent_deg(const geometry::GroundLocaliser& localiser, double theta2_joint_deg,
                            double from_m, double to_m) {
  constexpr int kSamples = 12;
  double narrowest = std::numeric_limits<double>::infinity();
  for (int step = 0; step <= kSamples; ++step) {
    const double range_m = std::max(0.1, from_m + (to_m - from_m) * step / kSamples);
    narrowest = std::min(narrowest, azimuth_extent_deg(localiser, theta2_joint_deg, range_m));
  }
  return narrowest;
}

}  // namespace

Expected<ScanPlan, std::string> plan_scan(const geometry::GroundLocaliser& localiser,
                                          const geometry::AimLimits& limits,
                                          const ScanConfig& config, double frame_rate_hz) {
  ScanPlan plan;
  plan.azimuth_min_deg = std::max(config.azimuth_min_deg, limits.joint1_min_deg);
  plan.azimuth_max_deg = std::min(config.azimuth_max_deg, limits.joint1_max_deg);
  if (!(plan.azimuth_max_deg > plan.azimuth_min_deg)) {
    return unexpected(std::string("the scan sector is empty within joint 1's limits"));
  }
  const double dwell_s = config.frames_in_view / frame_rate_hz;
  double needed_near_m = config.min_range_m;
  while (static_cast<int>(plan.rings.size()) < kMaxRings) {
    // The highest elevation whose near edge still reaches needed_near_m:
    // near grows with elevation, so bisect.
    double low = limits.joint2_min_deg;
    double high = limits.joint2_max_deg;
    const auto at_low = coverage_at(localiser, low);
    if (!at_low || at_low->near_m > needed_near_m) {
      std::ostringstream message;
      message << "the camera cannot see the ground " << needed_near_m
              << " m out at any elevation within joint 2's limits";
      return unexpected(message.str());
    }
    for (int step = 0; step < kBisectionSteps; ++step) {
      const double middle = 0.5 * (low + high);
      const auto at_middle = coverage_at(localiser, middle);
      if (at_middle && at_middle->near_m <= needed_near_m) {
        low = middle;
      } else {
        high = middle;
      }
    }
    if (coverage_at(localiser, low)->far_m >= limits.monitoring_radius_m) {
      // The last ring: look no higher than needed to reach a little past the
      // radius, which widens its overlap with the ring inside it.
      const double wanted_far_m = 1.02 * limits.monitoring_radius_m;
      double lowest = limits.joint2_min_deg;
      double highest = low;
      for (int step = 0; step < kBisectionSteps; ++step) {
        const double middle = 0.5 * (lowest + highest);
        const auto at_middle = coverage_at(localiser, middle);
        if (at_middle && at_middle->far_m >= wanted_far_m) {
          highest = middle;
        } else {
          lowest = middle;
        }
      }
      low = highest;
    }
    const Coverage coverage = *coverage_at(localiser, low);
    ScanRing ring;
    ring.theta2_joint_deg = low;
    ring.near_range_m = coverage.near_m;
    ring.far_range_m = coverage.far_m;
    plan.rings.push_back(ring);
    if (coverage.far_m >= limits.monitoring_radius_m) {
      // Each ring answers for the ground from the middle of its overlap with
      // the ring inside to the middle of its overlap with the ring outside;
      // its speed keeps every such point in view for the dwell time.
      for (std::size_t i = 0; i < plan.rings.size(); ++i) {
        const double from_m =
            i == 0 ? std::max(0.0, config.min_range_m)
                   : 0.5 * (plan.rings[i - 1].far_range_m + plan.rings[i].near_range_m);
        const double to_m =
            i + 1 == plan.rings.size()
                ? limits.monitoring_radius_m
                : 0.5 * (plan.rings[i].far_range_m + plan.rings[i + 1].near_range_m);
        const double extent_deg =
            narrowest_extent_deg(localiser, plan.rings[i].theta2_joint_deg, from_m, to_m);
        ScanRing& ring = plan.rings[i];
        ring.sweep_speed_dps = std::min(config.max_speed_dps, extent_deg / dwell_s);
        // A ground point at the sector's edge comes into view half the
        // extent before joint 1 points at it, and must stay in view for the
        // dwell's turn (and a frame more: the frames fall anywhere along it)
        // before the sweep turns back: where the speed is capped below
        // extent/dwell that is short of the edge, otherwise beyond it.
        // at_sector_ends turns at the sector's ends (within joint 1's limits
        // already).
        const double inset_deg =
            config.turns == ScanTurns::after_dwell
                ? 0.5 * extent_deg - ring.sweep_speed_dps * (dwell_s + 1.0 / frame_rate_hz)
                : 0.0;
        ring.sweep_min_deg = std::max(limits.joint1_min_deg, plan.azimuth_min_deg + inset_deg);
        ring.sweep_max_deg = std::min(limits.joint1_max_deg, plan.azimuth_max_deg - inset_deg);
        if (!(ring.sweep_max_deg > ring.sweep_min_deg)) {
          // A sector narrower than twice that: swept from end to end, which
          // keeps its edges in view for the dwell (the inset is positive),
          // where a stop at its middle would see them for a frame.
          ring.sweep_min_deg = plan.azimuth_min_deg;
          ring.sweep_max_deg = plan.azimuth_max_deg;
        }
      }
      plan.sweep_order.resize(plan.rings.size());
      for (std::size_t turn = 0; turn < plan.rings.size(); ++turn) {
        plan.sweep_order[turn] =
            config.order == ScanOrder::inner_first ? turn : plan.rings.size() - 1 - turn;
      }
      return plan;
    }
    const double next_near_m =
        coverage.far_m - config.ring_overlap_fraction * (coverage.far_m - coverage.near_m);
    if (!(next_near_m > needed_near_m)) {
      return unexpected(
          std::string("the scan rings make no progress outward: joint 2's upper "
                      "limit stops the camera short of the monitoring radius"));
    }
    needed_near_m = next_near_m;
  }
  return unexpected(std::string("the monitoring radius needs more than 6 scan rings"));
}

}  // namespace firetrack::control
