// Pixels whose ray does not meet the ground, and cameras that are not above
// it, are reported as failures, never as NaN, infinite or huge points.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "test_camera.hpp"

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using test::test_intrinsics;

GroundLocaliser localiser_at(double height_m, double link_m = 0.6) {
  RobotGeometry geometry;
  geometry.height_m = height_m;
  geometry.link_m = link_m;
  return GroundLocaliser(RobotKinematics(geometry), CameraModel(test_intrinsics()));
}

void expect_failure(const Expected<Eigen::Vector2d, LocaliseFailure>& result,
                    LocaliseFailure failure) {
  ASSERT_FALSE(result.has_value()) << "got " << result->x() << ", " << result->y();
  EXPECT_EQ(result.error(), failure) << describe(result.error());
}

// theta2 = 90: the optical axis is horizontal, so the centre row (v = cy)
// is the horizon and every row above it looks up.
TEST(LocalisationFailure, HorizonAndAboveAreReported) {
  const GroundLocaliser localiser = localiser_at(25.0);
  for (const double t1 : {0.0, 90.0, -135.0}) {
    const JointAngles joint{t1, 90.0};
    for (const double u : {0.0, 639.5, 1279.0}) {
      expect_failure(localiser.ground_from_pixel({u, 359.5}, joint),
                     LocaliseFailure::at_or_above_horizon);
      expect_failure(localiser.ground_from_pixel({u, 300.0}, joint),
                     LocaliseFailure::at_or_above_horizon);
      expect_failure(localiser.ground_from_pixel({u, 0.0}, joint),
                     LocaliseFailure::at_or_above_horizon);
    }
  }
}

// Half a pixel below the horizon the ray descends 0.5 / fx per unit ahead:
// the ground point is finite, H fx / 0.5 ahead of the camera.
TEST(LocalisationFailure, JustBelowTheHorizonIsFiniteAndFar) {
  const double height_m = 25.0;
  const double link_m = 0.6;
  const auto ground = localiser_at(height_m, link_m).ground_from_pixel({639.5, 360.0}, {0.0, 90.0});
  ASSERT_TRUE(ground.has_value());
  ASSERT_TRUE(ground->allFinite());
  const double expected_x = link_m + height_m * 1111.0 / 0.5;
  EXPECT_NEAR(ground->x(), expected_x, 1e-6 * expected_x);
  EXPECT_NEAR(ground->y(), 0.0, 1e-6);
}

// Nozzle raised 10 degrees above the horizon: the centre row looks up, the
// bottom row (17.9 degrees below the axis) still sees the ground.
TEST(LocalisationFailure, NozzleAboveTheHorizon) {
  const GroundLocaliser localiser = localiser_at(25.0);
  const JointAngles joint{30.0, 100.0};
  expect_failure(localiser.ground_from_pixel({639.5, 359.5}, joint),
                 LocaliseFailure::at_or_above_horizon);
  const auto bottom = localiser.ground_from_pixel({639.5, 719.0}, joint);
  ASSERT_TRUE(bottom.has_value());
  ASSERT_TRUE(bottom->allFinite());
  // Ray 100 - atan(359.5 / 1111) = 82.07 degrees from the vertical.
  const double angle = 100.0 * kDeg - std::atan(359.5 / 1111.0);
  const double camera_height = 25.0 - 0.6 * std::cos(100.0 * kDeg);
  const double radius = 0.6 * std::sin(100.0 * kDeg) + camera_height * std::tan(angle);
  EXPECT_NEAR(bottom->norm(), radius, 1e-9 * radius);
}

TEST(LocalisationFailure, CameraNotAboveGround) {
  // H = 0.3, L = 0.6, nozzle straight down: the camera is 0.3 m underground.
  expect_failure(localiser_at(0.3).ground_from_pixel({639.5, 359.5}, {0.0, 0.0}),
                 LocaliseFailure::camera_not_above_ground);
  // H = L, straight down: the camera is exactly on the ground.
  expect_failure(localiser_at(0.6).ground_from_pixel({100.0, 600.0}, {45.0, 0.0}),
                 LocaliseFailure::camera_not_above_ground);
}

TEST(LocalisationFailure, PaperFormReportsHorizonAndGround) {
  const double f = 0.004;
  const double pixel = 0.0254 / 7055.6;
  const auto horizon = paper_camera_point_from_offset(0.0, 0.0, f, 25.0, 90.0);
  ASSERT_FALSE(horizon.has_value());
  EXPECT_EQ(horizon.error(), LocaliseFailure::at_or_above_horizon);
  const auto above = paper_camera_point_from_offset(100 * pixel, -50 * pixel, f, 25.0, 90.0);
  ASSERT_FALSE(above.has_value());
  EXPECT_EQ(above.error(), LocaliseFailure::at_or_above_horizon);
  const auto below = paper_camera_point_from_offset(0.0, 0.5 * pixel, f, 25.0, 90.0);
  ASSERT_TRUE(below.has_value());
  EXPECT_TRUE(below->allFinite());
  for (const double height : {0.0, -1.0}) {
    const auto underground = paper_camera_point_from_offset(0.0, 0.0, f, height, 45.0);
    ASSERT_FALSE(underground.has_value());
    EXPECT_EQ(underground.error(), LocaliseFailure::camera_not_above_ground);
  }
}

// A non-finite pixel is the caller's mistake, but it must not come back as a
// NaN ground point, with or without distortion.
TEST(LocalisationFailure, NonFinitePixelIsAFailureNotANan) {
  CameraIntrinsics distorted = test_intrinsics();
  distorted.distortion.k1 = -0.12;
  RobotGeometry geometry;
  geometry.height_m = 25.0;
  geometry.link_m = 0.6;
  for (const CameraIntrinsics& intrinsics : {test_intrinsics(), distorted}) {
    const GroundLocaliser localiser{RobotKinematics(geometry), CameraModel(intrinsics)};
    for (const Eigen::Vector2d& pixel :
         {Eigen::Vector2d{std::nan(""), 300.0}, Eigen::Vector2d{600.0, std::nan("")},
          Eigen::Vector2d{std::numeric_limits<double>::infinity(), 300.0}}) {
      const auto ground = localiser.ground_from_pixel(pixel, {0.0, 60.0});
      EXPECT_FALSE(ground.has_value()) << ground->transpose();
    }
  }
}

TEST(LocalisationFailure, EveryFailureIsDescribed) {
  for (const LocaliseFailure failure :
       {LocaliseFailure::undistortion_failed, LocaliseFailure::at_or_above_horizon,
        LocaliseFailure::camera_not_above_ground}) {
    EXPECT_FALSE(describe(failure).empty());
    EXPECT_NE(describe(failure), "unknown localisation failure");
  }
}

// Where the lens model folds over (k1 = -0.5 peaks at a distorted radius of
// 0.544, 604 px), a corner pixel (734 px from the centre) has no ray.
TEST(LocalisationFailure, UndistortionFailureIsReported) {
  CameraIntrinsics intrinsics = test_intrinsics();
  intrinsics.distortion.k1 = -0.5;
  RobotGeometry geometry;
  geometry.height_m = 25.0;
  geometry.link_m = 0.6;
  const GroundLocaliser localiser{RobotKinematics(geometry), CameraModel(intrinsics)};
  expect_failure(localiser.ground_from_pixel({1279.0, 719.0}, {0.0, 45.0}),
                 LocaliseFailure::undistortion_failed);
}

}  // namespace
}  // namespace firetrack::geometry
