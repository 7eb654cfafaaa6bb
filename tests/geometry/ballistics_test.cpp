// JetBallistics against the closed-form projectile without drag, and the
// qualitative effects of drag and wind.
//
// Without drag the jet leaves the outlet, at height h0 = H - L cos t2 and
// L sin t2 out along the azimuth, with speed v along the nozzle: horizontal
// speed v sin t2, vertical speed -v cos t2 (t2 from the downward vertical).
// It lands after t = (vz + sqrt(vz^2 + 2 g h0)) / g, at a range of
// L sin t2 + v sin t2 t from the robot's axis.

#include "firetrack/geometry/ballistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "firetrack/geometry/kinematics.hpp"

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kHeightM = 25.0;
constexpr double kLinkM = 0.6;
constexpr double kJoint1OffsetDeg = 1.5;
constexpr double kJoint2OffsetDeg = -0.8;

RobotGeometry test_geometry(double height_m = kHeightM) {
  RobotGeometry geometry;
  geometry.height_m = height_m;
  geometry.link_m = kLinkM;
  geometry.joint1_zero_offset_deg = kJoint1OffsetDeg;
  geometry.joint2_zero_offset_deg = kJoint2OffsetDeg;
  return geometry;
}

JetParameters drag_free() {
  JetParameters jet;
  jet.pressure_mpa = 0.8;
  jet.nozzle_velocity_coefficient = 0.97;
  jet.drag_per_m = 0.0;
  return jet;
}

JetBallistics ballistics(const JetParameters& jet, double height_m = kHeightM) {
  return JetBallistics(RobotKinematics(test_geometry(height_m)), jet);
}

// Joint angles whose geometric angles are (t1, t2).
JointAngles joint_for(double geometric_t1, double geometric_t2) {
  return {geometric_t1 - kJoint1OffsetDeg, geometric_t2 - kJoint2OffsetDeg};
}

struct ClosedForm {
  double range_m;
  double flight_time_s;
};

ClosedForm projectile(double speed, double t2_deg, double gravity = kStandardGravityMps2) {
  const double s2 = std::sin(t2_deg * kDeg);
  const double c2 = std::cos(t2_deg * kDeg);
  const double h0 = kHeightM - kLinkM * c2;
  const double vz = -speed * c2;
  const double t = (vz + std::sqrt(vz * vz + 2.0 * gravity * h0)) / gravity;
  return {kLinkM * s2 + speed * s2 * t, t};
}

double bernoulli_speed(double pressure_mpa, double cv, double density) {
  return cv * std::sqrt(2.0 * pressure_mpa * 1e6 / density);
}

TEST(Ballistics, ExitSpeedIsBernoulli) {
  JetParameters jet = drag_free();
  EXPECT_NEAR(exit_speed_mps(jet), bernoulli_speed(0.8, 0.97, 998.2), 1e-12);
  // 0.5 MPa into 1000 kg/m^3 with an ideal nozzle: sqrt(1000) m/s.
  jet.pressure_mpa = 0.5;
  jet.nozzle_velocity_coefficient = 1.0;
  jet.water_density_kg_per_m3 = 1000.0;
  EXPECT_NEAR(exit_speed_mps(jet), std::sqrt(1000.0), 1e-12);
  // Four times the pressure, twice the speed.
  jet.pressure_mpa = 2.0;
  EXPECT_NEAR(exit_speed_mps(jet), 2.0 * std::sqrt(1000.0), 1e-12);
}

TEST(Ballistics, DragFreeRangeMatchesClosedForm) {
  const JetParameters jet = drag_free();
  const JetBallistics model = ballistics(jet);
  const double speed = bernoulli_speed(0.8, 0.97, 998.2);
  for (const double t2 : {10.0, 30.0, 45.0, 60.0, 68.55, 80.0, 90.0, 100.0, 120.0, 135.0}) {
    for (const double t1 : {-120.0, 0.0, 45.0}) {
      SCOPED_TRACE(testing::Message() << "t1 " << t1 << " t2 " << t2);
      const auto landing = model.landing(joint_for(t1, t2));
      ASSERT_TRUE(landing.has_value()) << describe(landing.error());
      const ClosedForm expected = projectile(speed, t2);
      EXPECT_NEAR(landing->range_m(), expected.range_m, 1e-3 * expected.range_m);  // 0.1 %
      EXPECT_NEAR(landing->range_m(), expected.range_m, 1e-6);  // and in fact far better
      EXPECT_NEAR(landing->flight_time_s, expected.flight_time_s, 1e-9);
      // Along the azimuth.
      EXPECT_NEAR(landing->ground_m.x(), expected.range_m * std::cos(t1 * kDeg), 1e-6);
      EXPECT_NEAR(landing->ground_m.y(), expected.range_m * std::sin(t1 * kDeg), 1e-6);
      // Impact: horizontal speed unchanged, vertical from energy.
      const double s2 = std::sin(t2 * kDeg);
      const double c2 = std::cos(t2 * kDeg);
      const double vz_impact = -std::sqrt(speed * speed * c2 * c2 +
                                          2.0 * kStandardGravityMps2 * (kHeightM - kLinkM * c2));
      EXPECT_NEAR(landing->impact_velocity_mps.head<2>().norm(), speed * s2, 1e-6);
      EXPECT_NEAR(landing->impact_velocity_mps.z(), vz_impact, 1e-3);
    }
  }
}

TEST(Ballistics, DragShortensTheRange) {
  const JointAngles command = joint_for(20.0, 70.0);
  double previous = ballistics(drag_free()).landing(command)->range_m();
  for (const double drag : {0.0005, 0.002, 0.005, 0.02}) {
    JetParameters jet = drag_free();
    jet.drag_per_m = drag;
    const auto landing = ballistics(jet).landing(command);
    ASSERT_TRUE(landing.has_value());
    EXPECT_LT(landing->range_m(), previous) << drag;
    previous = landing->range_m();
  }
}

// The jet is thrown along +y; a wind along +x can only act through drag,
// pushes the water downwind, and never faster than the wind itself.
TEST(Ballistics, CrossWindMovesTheLandingDownwind) {
  const JointAngles command = joint_for(90.0, 65.0);
  JetParameters jet = drag_free();
  jet.wind_mps = {5.0, 0.0};
  const auto no_drag = ballistics(jet).landing(command);
  ASSERT_TRUE(no_drag.has_value());
  EXPECT_NEAR(no_drag->ground_m.x(), 0.0, 1e-9);

  jet.drag_per_m = 0.003;
  const auto with_drag = ballistics(jet).landing(command);
  ASSERT_TRUE(with_drag.has_value());
  EXPECT_GT(with_drag->ground_m.x(), 0.05);
  EXPECT_LT(with_drag->ground_m.x(), 5.0 * with_drag->flight_time_s);

  jet.wind_mps = {-5.0, 0.0};
  const auto other_way = ballistics(jet).landing(command);
  ASSERT_TRUE(other_way.has_value());
  EXPECT_NEAR(other_way->ground_m.x(), -with_drag->ground_m.x(), 1e-6);
}

TEST(Ballistics, TailWindLengthensAndHeadWindShortens) {
  const JointAngles command = joint_for(0.0, 65.0);
  JetParameters jet = drag_free();
  jet.drag_per_m = 0.003;
  const double calm = ballistics(jet).landing(command)->range_m();
  jet.wind_mps = {4.0, 0.0};
  const double tail = ballistics(jet).landing(command)->range_m();
  jet.wind_mps = {-4.0, 0.0};
  const double head = ballistics(jet).landing(command)->range_m();
  EXPECT_GT(tail, calm + 0.1);
  EXPECT_LT(head, calm - 0.1);
}

// Without drag the slope is the derivative of the closed form, here a
// central difference of it over +-0.001 degrees.
TEST(Ballistics, RangeSlopeMatchesClosedFormDerivative) {
  const JetBallistics model = ballistics(drag_free());
  const double speed = bernoulli_speed(0.8, 0.97, 998.2);
  for (const double t2 : {40.0, 60.0, 75.0, 120.0, 150.0}) {
    const double h = 0.001;
    const double expected =
        (projectile(speed, t2 + h).range_m - projectile(speed, t2 - h).range_m) / (2.0 * h);
    const auto slope = model.range_slope_m_per_deg(joint_for(10.0, t2));
    ASSERT_TRUE(slope.has_value());
    EXPECT_NEAR(*slope, expected, 1e-4 * std::abs(expected) + 1e-6) << t2;
  }
  // Past the elevation of greatest range the slope turns negative.
  EXPECT_LT(*model.range_slope_m_per_deg(joint_for(10.0, 150.0)), 0.0);
}

TEST(Ballistics, RangeSlopeWithDragMatchesOwnFiniteDifference) {
  JetParameters jet = drag_free();
  jet.drag_per_m = 0.003;
  const JetBallistics model = ballistics(jet);
  for (const double t2 : {45.0, 60.0, 70.0}) {
    const JointAngles command = joint_for(-30.0, t2);
    const double h = 0.1;
    const double upper = model.landing({command.theta1_deg, command.theta2_deg + h})->range_m();
    const double lower = model.landing({command.theta1_deg, command.theta2_deg - h})->range_m();
    const double expected = (upper - lower) / (2.0 * h);
    const auto slope = model.range_slope_m_per_deg(command);
    ASSERT_TRUE(slope.has_value());
    EXPECT_GT(*slope, 0.0);
    EXPECT_NEAR(*slope, expected, 1e-3 * expected) << t2;
  }
}

TEST(Ballistics, TrajectoryRunsFromOutletToLanding) {
  const JetParameters jet = drag_free();
  const JetBallistics model = ballistics(jet);
  const double t1 = 30.0;
  const double t2 = 60.0;
  const JointAngles command = joint_for(t1, t2);
  const double speed = exit_speed_mps(jet);
  const Eigen::Vector3d direction{std::sin(t2 * kDeg) * std::cos(t1 * kDeg),
                                  std::sin(t2 * kDeg) * std::sin(t1 * kDeg), -std::cos(t2 * kDeg)};
  const Eigen::Vector3d outlet = Eigen::Vector3d{0.0, 0.0, kHeightM} + kLinkM * direction;

  std::vector<Eigen::Vector3d> points;
  const double period = 0.1;
  const auto landing = model.trajectory(command, period, points);
  ASSERT_TRUE(landing.has_value());
  ASSERT_GE(points.size(), 3u);
  EXPECT_NEAR((points.front() - outlet).norm(), 0.0, 1e-12);
  const auto direct = model.landing(command);
  ASSERT_TRUE(direct.has_value());
  EXPECT_NEAR(
      (points.back() - Eigen::Vector3d{direct->ground_m.x(), direct->ground_m.y(), 0.0}).norm(),
      0.0, 1e-12);
  // One point per period from t = 0 while airborne, then the landing point.
  const auto samples = static_cast<std::size_t>(std::floor(direct->flight_time_s / period)) + 1;
  EXPECT_EQ(points.size(), samples + 1);
  // Every sample lies on the parabola at its own time.
  const double horizontal_speed = speed * std::sin(t2 * kDeg);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double time = (points[i] - outlet).head<2>().norm() / horizontal_speed;
    EXPECT_NEAR(time, period * static_cast<double>(i), 1e-9) << i;
    const double z =
        outlet.z() + speed * direction.z() * time - 0.5 * kStandardGravityMps2 * time * time;
    EXPECT_NEAR(points[i].z(), z, 1e-9) << i;
    EXPECT_GT(points[i].z(), 0.0);
  }
  // The buffer is refilled, not appended to.
  const std::size_t size = points.size();
  ASSERT_TRUE(model.trajectory(command, period, points).has_value());
  EXPECT_EQ(points.size(), size);
  // A non-positive period is refused and leaves nothing behind.
  const auto refused = model.trajectory(command, 0.0, points);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error(), BallisticsFailure::invalid_parameters);
  EXPECT_TRUE(points.empty());
}

TEST(Ballistics, OutletNotAboveGroundFails) {
  // H = 0.5, L = 0.6, nozzle straight down: the outlet is 0.1 m underground.
  const auto below = ballistics(drag_free(), 0.5).landing(joint_for(0.0, 0.0));
  ASSERT_FALSE(below.has_value());
  EXPECT_EQ(below.error(), BallisticsFailure::outlet_not_above_ground);
  std::vector<Eigen::Vector3d> points;
  const auto path = ballistics(drag_free(), 0.5).trajectory(joint_for(0.0, 0.0), 0.1, points);
  ASSERT_FALSE(path.has_value());
  EXPECT_EQ(path.error(), BallisticsFailure::outlet_not_above_ground);
  EXPECT_TRUE(points.empty());
  const auto slope = ballistics(drag_free(), 0.5).range_slope_m_per_deg(joint_for(0.0, 0.0));
  ASSERT_FALSE(slope.has_value());
  EXPECT_EQ(slope.error(), BallisticsFailure::outlet_not_above_ground);
}

TEST(Ballistics, InvalidParametersAndEndlessFlightFail) {
  const JointAngles command = joint_for(0.0, 90.0);
  const auto fails_with = [&](const JetParameters& jet, BallisticsFailure failure) {
    const auto landing = ballistics(jet).landing(command);
    ASSERT_FALSE(landing.has_value());
    EXPECT_EQ(landing.error(), failure) << describe(landing.error());
  };
  JetParameters jet = drag_free();
  jet.pressure_mpa = 0.0;
  fails_with(jet, BallisticsFailure::invalid_parameters);
  jet = drag_free();
  jet.step_s = 0.0;
  fails_with(jet, BallisticsFailure::invalid_parameters);
  jet = drag_free();
  jet.drag_per_m = -0.001;
  fails_with(jet, BallisticsFailure::invalid_parameters);
  jet = drag_free();
  jet.wind_mps = {std::numeric_limits<double>::quiet_NaN(), 0.0};
  fails_with(jet, BallisticsFailure::invalid_parameters);
  jet = drag_free();
  jet.max_flight_s = 0.0;
  fails_with(jet, BallisticsFailure::invalid_parameters);
  // Thrown level from 25 m the jet falls for sqrt(2 h0 / g) = 2.26 s; allow one second.
  jet = drag_free();
  ASSERT_GT(projectile(exit_speed_mps(jet), 90.0).flight_time_s, 2.0);
  jet.max_flight_s = 1.0;
  fails_with(jet, BallisticsFailure::no_landing_within_max_flight);
}

}  // namespace
}  // namespace firetrack::geometry
