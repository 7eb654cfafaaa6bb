#include "firetrack/geometry/aim_solver.hpp"

#include <cmath>

#include "firetrack/geometry/angles.hpp"

namespace firetrack::geometry {

namespace {

// Below this distance from the axis the azimuth of the target is noise.
constexpr double kDirectlyBelowRadiusM = 1e-9;

// The angle equal to azimuth_deg modulo 360 that lies within [min, max]
// nearest to current_deg, or nullopt where no turn of it fits.
std::optional<double> azimuth_within_limits(double azimuth_deg, double current_deg, double min_deg,
                                            double max_deg) {
  const double nearest = current_deg + wrap_degrees(azimuth_deg - current_deg);
  std::optional<double> best;
  for (int turns = -2; turns <= 2; ++turns) {
    const double candidate = nearest + 360.0 * turns;
    if (candidate < min_deg || candidate > max_deg) continue;
    if (!best || std::abs(candidate - current_deg) < std::abs(*best - current_deg))
      best = candidate;
  }
  return best;
}

}  // namespace

std::string_view describe(AimFailure failure) {
  switch (failure) {
    case AimFailure::target_not_finite:
      return "the target is not a finite ground point";
    case AimFailure::outside_monitoring_radius:
      return "the target lies outside the monitoring radius";
    case AimFailure::joint1_out_of_limits:
      return "the azimuth lies outside joint 1's limits";
    case AimFailure::joint2_out_of_limits:
      return "the compensated elevation lies outside joint 2's limits";
  }
  return "unknown aim failure";
}

AimSolver::AimSolver(const RobotKinematics& kinematics, const ElevationCompensation& compensation,
                     const AimLimits& limits)
    : kinematics_(kinematics), compensation_(compensation), limits_(limits) {}

AimSolution AimSolver::aim(const Eigen::Vector2d& target_m, double current_theta1_deg) const {
  AimSolution solution;
  if (!target_m.allFinite()) {
    solution.failure = AimFailure::target_not_finite;
    return solution;
  }
  const double range_m = target_m.norm();
  const double height_m = kinematics_.geometry().height_m;

  // Eq 8 in its atan2 form: right in all four quadrants.
  const double current_geometric_theta1_deg =
      current_theta1_deg + kinematics_.geometry().joint1_zero_offset_deg;
  solution.theta1_deg = range_m > kDirectlyBelowRadiusM
                            ? degrees_from_radians(std::atan2(target_m.y(), target_m.x()))
                            : wrap_degrees(current_geometric_theta1_deg);
  solution.line_of_sight_theta2_deg = degrees_from_radians(std::atan2(range_m, height_m));
  // Eq 9, continuous form.
  solution.compensation_deg = compensation_.compensation_deg(solution.line_of_sight_theta2_deg);

  const JointAngles joint = kinematics_.joint_from_geometric(
      {solution.theta1_deg, solution.line_of_sight_theta2_deg + solution.compensation_deg});
  solution.command = joint;

  if (range_m > limits_.monitoring_radius_m) {
    solution.failure = AimFailure::outside_monitoring_radius;
    return solution;
  }
  const std::optional<double> theta1_joint_deg = azimuth_within_limits(
      joint.theta1_deg, current_theta1_deg, limits_.joint1_min_deg, limits_.joint1_max_deg);
  if (!theta1_joint_deg) {
    solution.failure = AimFailure::joint1_out_of_limits;
    return solution;
  }
  solution.command.theta1_deg = *theta1_joint_deg;
  if (joint.theta2_deg < limits_.joint2_min_deg || joint.theta2_deg > limits_.joint2_max_deg) {
    solution.failure = AimFailure::joint2_out_of_limits;
  }
  return solution;
}

}  // namespace firetrack::geometry
