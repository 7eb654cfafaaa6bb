// AimSolver: targets that cannot be served are reported, never clamped;
// theta1 is taken in the turn that the joint's limits allow.

#include "firetrack/geometry/aim_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "firetrack/geometry/compensation.hpp"
#include "firetrack/geometry/kinematics.hpp"

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kHeightM = 25.0;

ElevationCompensation paper_compensation() {
  return ElevationCompensation::create({35.0, 50.0, 55.0, 60.0, 65.0}, {0.10, 0.20, 0.30, 0.40})
      .value();
}

RobotGeometry geometry_with_offsets(double joint1_offset_deg = 0.0,
                                    double joint2_offset_deg = 0.0) {
  RobotGeometry geometry;
  geometry.height_m = kHeightM;
  geometry.link_m = 0.6;
  geometry.joint1_zero_offset_deg = joint1_offset_deg;
  geometry.joint2_zero_offset_deg = joint2_offset_deg;
  return geometry;
}

AimLimits wide_limits() {
  AimLimits limits;
  limits.monitoring_radius_m = 60.0;
  limits.joint1_min_deg = -180.0;
  limits.joint1_max_deg = 180.0;
  limits.joint2_min_deg = 0.0;
  limits.joint2_max_deg = 90.0;
  return limits;
}

AimSolver solver(const AimLimits& limits, const RobotGeometry& geometry = geometry_with_offsets()) {
  return AimSolver(RobotKinematics(geometry), paper_compensation(), limits);
}

Eigen::Vector2d at(double range_m, double azimuth_deg) {
  return range_m * Eigen::Vector2d{std::cos(azimuth_deg * kDeg), std::sin(azimuth_deg * kDeg)};
}

void expect_failure(const AimSolution& solution, AimFailure failure) {
  ASSERT_FALSE(solution.reachable());
  EXPECT_EQ(*solution.failure, failure) << describe(*solution.failure);
}

TEST(AimSolver, AzimuthIsRightInAllFourQuadrants) {
  const AimSolver aim = solver(wide_limits());
  for (const double azimuth : {10.0, 100.0, 170.0, -170.0, -100.0, -10.0, 180.0, -90.0}) {
    const AimSolution solution = aim.aim(at(30.0, azimuth), azimuth);
    ASSERT_TRUE(solution.reachable()) << azimuth;
    EXPECT_NEAR(std::remainder(solution.theta1_deg - azimuth, 360.0), 0.0, 1e-9) << azimuth;
    EXPECT_NEAR(std::remainder(solution.command.theta1_deg - azimuth, 360.0), 0.0, 1e-9);
    EXPECT_NEAR(solution.line_of_sight_theta2_deg, std::atan(30.0 / kHeightM) / kDeg, 1e-12);
  }
}

TEST(AimSolver, BeyondTheMonitoringRadius) {
  const AimSolver aim = solver(wide_limits());
  expect_failure(aim.aim({50.0, 40.0}), AimFailure::outside_monitoring_radius);  // 64.0 m
  expect_failure(aim.aim(at(60.001, -135.0)), AimFailure::outside_monitoring_radius);
  EXPECT_TRUE(aim.aim({60.0, 0.0}).reachable());  // on the boundary
  EXPECT_TRUE(aim.aim({36.0, -48.0}).reachable());
}

// Joint 2 at most 65 degrees (the paper's range). A fire at 62 degrees line
// of sight is inside that, but its compensation, 1.5 + 1.0 + 1.5 + 0.4 * 2
// = 4.8 degrees, takes the command to 66.8: unreachable, and not clamped.
TEST(AimSolver, CompensatedElevationAboveJointTwoLimit) {
  AimLimits limits = wide_limits();
  limits.joint2_max_deg = 65.0;
  const AimSolver aim = solver(limits);
  const AimSolution solution = aim.aim(at(kHeightM * std::tan(62.0 * kDeg), 30.0));
  EXPECT_NEAR(solution.line_of_sight_theta2_deg, 62.0, 1e-9);
  EXPECT_NEAR(solution.compensation_deg, 4.8, 1e-9);
  EXPECT_NEAR(solution.command.theta2_deg, 66.8, 1e-9);
  expect_failure(solution, AimFailure::joint2_out_of_limits);
  // 55 degrees needs 1.5 + 1.0 = 2.5: 57.5, fine.
  EXPECT_TRUE(aim.aim(at(kHeightM * std::tan(55.0 * kDeg), 30.0)).reachable());
}

// Limits are in the joints' own angles: with a +2 degree zero offset the
// 66.8 degree geometric command is 64.8 at the joint, inside 65.
TEST(AimSolver, JointTwoLimitsApplyToJointAngles) {
  AimLimits limits = wide_limits();
  limits.joint2_max_deg = 65.0;
  const AimSolver aim = solver(limits, geometry_with_offsets(0.0, 2.0));
  const AimSolution solution = aim.aim(at(kHeightM * std::tan(62.0 * kDeg), 30.0));
  ASSERT_TRUE(solution.reachable());
  EXPECT_NEAR(solution.command.theta2_deg, 64.8, 1e-9);
}

TEST(AimSolver, JointOneLimitsThatExcludeTheAzimuth) {
  AimLimits limits = wide_limits();
  limits.joint1_min_deg = -90.0;
  limits.joint1_max_deg = 90.0;
  const AimSolver aim = solver(limits);
  // 135 degrees, and 135 +- 360, all lie outside [-90, 90].
  expect_failure(aim.aim({-10.0, 10.0}), AimFailure::joint1_out_of_limits);
  expect_failure(aim.aim({-10.0, -10.0}, 80.0), AimFailure::joint1_out_of_limits);
  EXPECT_TRUE(aim.aim({10.0, 10.0}).reachable());
  EXPECT_TRUE(aim.aim({0.0, -10.0}).reachable());  // -90, on the limit
}

TEST(AimSolver, NonFiniteTarget) {
  const AimSolver aim = solver(wide_limits());
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  expect_failure(aim.aim({nan, 10.0}), AimFailure::target_not_finite);
  expect_failure(aim.aim({10.0, nan}), AimFailure::target_not_finite);
  expect_failure(aim.aim({inf, 0.0}), AimFailure::target_not_finite);
  expect_failure(aim.aim({0.0, -inf}), AimFailure::target_not_finite);
}

// Joint 1 turns over [0, 400]. A fire at azimuth -20 can only be served at
// 340; one at 20 at either 20 or 380, whichever is nearer the current angle.
TEST(AimSolver, AzimuthTakenInTheTurnTheLimitsAllow) {
  AimLimits limits = wide_limits();
  limits.joint1_min_deg = 0.0;
  limits.joint1_max_deg = 400.0;
  const AimSolver aim = solver(limits);

  const AimSolution wrapped = aim.aim(at(30.0, -20.0), 0.0);
  ASSERT_TRUE(wrapped.reachable());
  EXPECT_NEAR(wrapped.theta1_deg, -20.0, 1e-9);
  EXPECT_NEAR(wrapped.command.theta1_deg, 340.0, 1e-9);

  const AimSolution low = aim.aim(at(30.0, 20.0), 10.0);
  ASSERT_TRUE(low.reachable());
  EXPECT_NEAR(low.command.theta1_deg, 20.0, 1e-9);

  const AimSolution high = aim.aim(at(30.0, 20.0), 390.0);
  ASSERT_TRUE(high.reachable());
  EXPECT_NEAR(high.command.theta1_deg, 380.0, 1e-9);

  // With a +5 degree zero offset, azimuth -20 is joint -25, served at 335.
  const AimSolver offset = solver(limits, geometry_with_offsets(5.0, 0.0));
  const AimSolution shifted = offset.aim(at(30.0, -20.0), 0.0);
  ASSERT_TRUE(shifted.reachable());
  EXPECT_NEAR(shifted.command.theta1_deg, 335.0, 1e-9);
}

TEST(AimSolver, TargetDirectlyBelowKeepsTheCurrentAzimuth) {
  AimLimits limits = wide_limits();
  limits.joint1_min_deg = -360.0;
  limits.joint1_max_deg = 360.0;
  const AimSolver aim = solver(limits, geometry_with_offsets(3.0, 0.0));
  for (const double current : {-250.0, -30.0, 0.0, 123.0, 200.0, 359.0}) {
    const AimSolution solution = aim.aim({0.0, 0.0}, current);
    ASSERT_TRUE(solution.reachable()) << current;
    EXPECT_NEAR(solution.command.theta1_deg, current, 1e-9);
    EXPECT_NEAR(std::remainder(solution.theta1_deg - (current + 3.0), 360.0), 0.0, 1e-9);
    EXPECT_EQ(solution.line_of_sight_theta2_deg, 0.0);
    EXPECT_EQ(solution.compensation_deg, 0.0);
    EXPECT_EQ(solution.command.theta2_deg, 0.0);
  }
}

TEST(AimSolver, EveryFailureIsDescribed) {
  for (const AimFailure failure :
       {AimFailure::target_not_finite, AimFailure::outside_monitoring_radius,
        AimFailure::joint1_out_of_limits, AimFailure::joint2_out_of_limits}) {
    EXPECT_NE(describe(failure), "unknown aim failure");
  }
}

}  // namespace
}  // namespace firetrack::geometry
