// The paper's experiment (section 5): the robot 25 m up, fires at (15,15),
// (25,25), (35,35) and (45,45) m. Each is seen by the camera, localised, and
// aimed at with eq 8 and the compensation of eq 9.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "firetrack/geometry/aim_solver.hpp"
#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/compensation.hpp"
#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "test_camera.hpp"

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kHeightM = 25.0;
const std::vector<double> kBreakpoints{35.0, 50.0, 55.0, 60.0, 65.0};
const std::vector<double> kSlopes{0.10, 0.20, 0.30, 0.40};

// Continuous eq 9, written out: each segment adds its slope times the part
// of the elevation inside it; the last slope runs on past 65 degrees.
double expected_compensation_deg(double los_deg) {
  double total = 0.0;
  if (los_deg > 35.0) total += 0.10 * (std::min(los_deg, 50.0) - 35.0);
  if (los_deg > 50.0) total += 0.20 * (std::min(los_deg, 55.0) - 50.0);
  if (los_deg > 55.0) total += 0.30 * (std::min(los_deg, 60.0) - 55.0);
  if (los_deg > 60.0) total += 0.40 * (los_deg - 60.0);
  return total;
}

RobotGeometry paper_geometry() {
  RobotGeometry geometry;
  geometry.height_m = kHeightM;
  geometry.link_m = 0.6;
  geometry.joint1_zero_offset_deg = 1.2;
  geometry.joint2_zero_offset_deg = -0.7;
  return geometry;
}

AimSolver paper_solver() {
  AimLimits limits;
  limits.monitoring_radius_m = 70.0;
  limits.joint2_max_deg = 90.0;
  return AimSolver(RobotKinematics(paper_geometry()),
                   ElevationCompensation::create(kBreakpoints, kSlopes).value(), limits);
}

struct PaperPoint {
  double coordinate_m;
  double line_of_sight_deg;  // atan(sqrt(2) c / 25), worked by hand
};

// sqrt(2) * 15 = 21.213 m -> 40.316 deg; 35.355 m -> 54.736; 49.497 m ->
// 63.203; 63.640 m -> 68.553.
const PaperPoint kPaperPoints[] = {{15.0, 40.316}, {25.0, 54.736}, {35.0, 63.203}, {45.0, 68.553}};

TEST(PaperTestPoints, AimSolverGivesEquationEight) {
  const AimSolver solver = paper_solver();
  for (const PaperPoint& point : kPaperPoints) {
    SCOPED_TRACE(point.coordinate_m);
    const Eigen::Vector2d target{point.coordinate_m, point.coordinate_m};
    const AimSolution solution = solver.aim(target);
    ASSERT_TRUE(solution.reachable());
    EXPECT_NEAR(solution.theta1_deg, 45.0, 1e-12);
    const double range = std::sqrt(2.0) * point.coordinate_m;
    EXPECT_NEAR(solution.line_of_sight_theta2_deg, std::atan(range / kHeightM) / kDeg, 1e-12);
    EXPECT_NEAR(solution.line_of_sight_theta2_deg, point.line_of_sight_deg, 1e-3);
  }
}

TEST(PaperTestPoints, CommandIsLineOfSightPlusCompensation) {
  const AimSolver solver = paper_solver();
  const RobotGeometry geometry = paper_geometry();
  for (const PaperPoint& point : kPaperPoints) {
    SCOPED_TRACE(point.coordinate_m);
    const AimSolution solution = solver.aim({point.coordinate_m, point.coordinate_m});
    ASSERT_TRUE(solution.reachable());
    const double compensation = expected_compensation_deg(solution.line_of_sight_theta2_deg);
    EXPECT_NEAR(solution.compensation_deg, compensation, 1e-12);
    EXPECT_GT(solution.compensation_deg, 0.0);  // every point is past 35 degrees
    // The joints take geometric angle minus zero offset.
    EXPECT_NEAR(solution.command.theta1_deg, 45.0 - geometry.joint1_zero_offset_deg, 1e-12);
    EXPECT_NEAR(solution.command.theta2_deg,
                solution.line_of_sight_theta2_deg + compensation - geometry.joint2_zero_offset_deg,
                1e-12);
  }
  // The far point by hand: 1.5 + 1.0 + 1.5 + 0.4 * 8.553 = 7.421 degrees.
  EXPECT_NEAR(solver.aim({45.0, 45.0}).compensation_deg, 7.421, 1e-3);
}

// The camera sees each fire while the robot scans: the azimuth a few
// degrees off and the nozzle a few degrees short. The localised fire is
// where it was, and aiming at it gives eq 8 again.
TEST(PaperTestPoints, LocalisedThenAimed) {
  const CameraIntrinsics intrinsics = test::test_intrinsics();
  const RobotGeometry geometry = paper_geometry();
  const GroundLocaliser localiser{RobotKinematics(geometry), CameraModel(intrinsics)};
  const AimSolver solver = paper_solver();
  for (const PaperPoint& point : kPaperPoints) {
    SCOPED_TRACE(point.coordinate_m);
    const Eigen::Vector2d fire{point.coordinate_m, point.coordinate_m};
    const JointAngles scanning{41.0 - geometry.joint1_zero_offset_deg,
                               point.line_of_sight_deg - 4.0 - geometry.joint2_zero_offset_deg};
    const auto pixel = localiser.pixel_from_ground(fire, scanning);
    ASSERT_TRUE(pixel.has_value());
    const auto localised = localiser.ground_from_pixel(*pixel, scanning);
    ASSERT_TRUE(localised.has_value());
    EXPECT_NEAR((*localised - fire).norm(), 0.0, 1e-6);
    const AimSolution solution = solver.aim(*localised, scanning.theta1_deg);
    ASSERT_TRUE(solution.reachable());
    EXPECT_NEAR(solution.theta1_deg, 45.0, 1e-6);
    EXPECT_NEAR(solution.line_of_sight_theta2_deg, point.line_of_sight_deg, 1e-3);
  }
}

}  // namespace
}  // namespace firetrack::geometry
