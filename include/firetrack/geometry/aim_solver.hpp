#pragma once
// Ground target -> joint command: eq 8 for the line of sight, eq 9 for the
// elevation compensation. A target that cannot be served is reported, never
// clamped into range.

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "firetrack/geometry/compensation.hpp"
#include "firetrack/geometry/kinematics.hpp"

namespace firetrack::geometry {

struct AimLimits {
  double monitoring_radius_m = 0.0;
  // Mechanical limits of the joints, in the joints' own angles.
  double joint1_min_deg = -180.0;
  double joint1_max_deg = 180.0;
  double joint2_min_deg = 0.0;
  double joint2_max_deg = 120.0;
};

enum class AimFailure {
  target_not_finite,
  outside_monitoring_radius,
  joint1_out_of_limits,
  joint2_out_of_limits,
};

std::string_view describe(AimFailure failure);

struct AimSolution {
  // Geometric angles: eq 8's azimuth and line-of-sight elevation, eq 9's
  // compensation.
  double theta1_deg = 0.0;
  double line_of_sight_theta2_deg = 0.0;
  double compensation_deg = 0.0;
  // What to send to the joints: theta1 and theta2 + compensation, with the
  // zero offsets removed and theta1 taken in the turn nearest the current
  // position that the joint's limits allow.
  JointAngles command;
  std::optional<AimFailure> failure;  // empty when reachable
  bool reachable() const { return !failure.has_value(); }
};

class AimSolver {
 public:
  AimSolver(const RobotKinematics& kinematics, const ElevationCompensation& compensation,
            const AimLimits& limits);

  // current_theta1_deg picks among equivalent azimuths (and serves a target
  // directly below the robot, whose azimuth is arbitrary).
  AimSolution aim(const Eigen::Vector2d& target_m, double current_theta1_deg = 0.0) const;

  const ElevationCompensation& compensation() const { return compensation_; }
  const AimLimits& limits() const { return limits_; }

 private:
  RobotKinematics kinematics_;
  ElevationCompensation compensation_;
  AimLimits limits_;
};

}  // namespace firetrack::geometry
