// GroundLocaliser: pixel <-> ground through the camera on link 2 (paper eq 1-7).
//
// Expected values come from the conventions in kinematics.hpp, derived here by
// hand: for geometric angles (t1, t2) the nozzle frame's axes in the ground
// frame are
//   z = ( sin t2 cos t1,  sin t2 sin t1, -cos t2)   along the jet
//   x = ( sin t1,        -cos t1,         0     )   horizontal, to the right
//   y = z cross x = (-cos t1 cos t2, -sin t1 cos t2, -sin t2)
// and the nozzle axis passes through the pivot (0, 0, H), so it meets the
// ground at H tan t2 along the azimuth whatever L is.

#include "firetrack/geometry/localisation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/kinematics.hpp"
#include "test_camera.hpp"

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using test::test_intrinsics;

Distortion test_distortion() {
  Distortion d;
  d.k1 = -0.12;
  d.k2 = 0.03;
  d.p1 = 0.0005;
  d.p2 = -0.0003;
  d.k3 = 0.0;
  return d;
}

RobotGeometry plain_geometry(double height_m, double link_m = 0.6) {
  RobotGeometry g;
  g.height_m = height_m;
  g.link_m = link_m;
  return g;
}

GroundLocaliser make_localiser(const RobotGeometry& geometry,
                               const CameraIntrinsics& intrinsics = test_intrinsics()) {
  return GroundLocaliser(RobotKinematics(geometry), CameraModel(intrinsics));
}

struct RoundTripStats {
  int total = 0;
  int tested = 0;
  int not_in_view = 0;
  double max_error_m = 0.0;
};

// Project every grid point to a pixel and localise it back, with joint angles
// that keep the point in view but off the image centre: the azimuth 3 degrees
// past the point and the elevation 3 degrees short of its line of sight.
RoundTripStats round_trip_grid(const RobotGeometry& geometry, const CameraIntrinsics& intrinsics,
                               double tolerance_m) {
  const GroundLocaliser localiser = make_localiser(geometry, intrinsics);
  RoundTripStats stats;
  for (double radius_m = 2.0; radius_m <= 60.0; radius_m += 4.0) {
    for (double azimuth_deg = -180.0; azimuth_deg < 180.0; azimuth_deg += 15.0) {
      ++stats.total;
      const Eigen::Vector2d ground{radius_m * std::cos(azimuth_deg * kDeg),
                                   radius_m * std::sin(azimuth_deg * kDeg)};
      const double line_of_sight_deg = std::atan(radius_m / geometry.height_m) / kDeg;
      const double geometric_theta1_deg = azimuth_deg + 3.0;
      const double geometric_theta2_deg = std::clamp(line_of_sight_deg - 3.0, 0.0, 85.0);
      // The joints report geometric angle minus zero offset.
      const JointAngles joint{geometric_theta1_deg - geometry.joint1_zero_offset_deg,
                              geometric_theta2_deg - geometry.joint2_zero_offset_deg};
      const std::optional<Eigen::Vector2d> pixel = localiser.pixel_from_ground(ground, joint);
      if (!pixel) {
        ++stats.not_in_view;
        continue;
      }
      ++stats.tested;
      const Eigen::Vector2d centre{intrinsics.cx_px, intrinsics.cy_px};
      EXPECT_GT((*pixel - centre).norm(), 5.0) << "r " << radius_m << " az " << azimuth_deg;
      const auto back = localiser.ground_from_pixel(*pixel, joint);
      if (!back) {
        ADD_FAILURE() << "r " << radius_m << " az " << azimuth_deg << ": "
                      << describe(back.error());
        continue;
      }
      const double error_m = (*back - ground).norm();
      stats.max_error_m = std::max(stats.max_error_m, error_m);
      EXPECT_LE(error_m, tolerance_m)
          << "H " << geometry.height_m << " r " << radius_m << " az " << azimuth_deg;
    }
  }
  return stats;
}

void expect_most_points_tested(const RoundTripStats& stats) {
  // 15 radii x 24 azimuths.
  EXPECT_EQ(stats.total, 15 * 24);
  EXPECT_GE(stats.tested, stats.total * 9 / 10)
      << stats.not_in_view << " of " << stats.total << " points were not in view";
}

TEST(LocalisationRoundTrip, WithoutDistortionWithinOneMillimetre) {
  for (const double height_m : {10.0, 25.0, 40.0}) {
    SCOPED_TRACE(height_m);
    const RoundTripStats stats = round_trip_grid(plain_geometry(height_m), test_intrinsics(), 1e-3);
    expect_most_points_tested(stats);
  }
}

TEST(LocalisationRoundTrip, WithDistortionWithinOneCentimetre) {
  for (const double height_m : {10.0, 25.0, 40.0}) {
    SCOPED_TRACE(height_m);
    const RoundTripStats stats =
        round_trip_grid(plain_geometry(height_m), test_intrinsics(test_distortion()), 1e-2);
    expect_most_points_tested(stats);
  }
}

TEST(LocalisationRoundTrip, WithDistortionMountErrorsAndZeroOffsetsWithinOneCentimetre) {
  for (const double height_m : {10.0, 25.0, 40.0}) {
    SCOPED_TRACE(height_m);
    RobotGeometry geometry = plain_geometry(height_m);
    geometry.camera_mount.offset_m = {0.05, -0.12, 0.03};
    geometry.camera_mount.roll_deg = 0.4;
    geometry.camera_mount.pitch_deg = -1.5;
    geometry.camera_mount.yaw_deg = 0.7;
    geometry.joint1_zero_offset_deg = 1.8;
    geometry.joint2_zero_offset_deg = -0.9;
    const RoundTripStats stats =
        round_trip_grid(geometry, test_intrinsics(test_distortion()), 1e-2);
    expect_most_points_tested(stats);
  }
}

// The principal point sees along the optical axis; for a camera mounted
// without error that is the nozzle axis, which meets the ground at H tan t2.
TEST(LocalisationClosedForm, PrincipalPointLiesOnTheNozzleAxis) {
  const double height_m = 25.0;
  const GroundLocaliser localiser = make_localiser(plain_geometry(height_m));
  for (const double t1 : {-170.0, -95.0, -30.0, 0.0, 45.0, 135.0, 180.0}) {
    for (const double t2 : {0.0, 20.0, 40.3, 54.7, 68.5, 80.0}) {
      const auto ground = localiser.ground_from_pixel({639.5, 359.5}, {t1, t2});
      ASSERT_TRUE(ground.has_value());
      const double radius = height_m * std::tan(t2 * kDeg);
      EXPECT_NEAR(ground->x(), radius * std::cos(t1 * kDeg), 1e-9);
      EXPECT_NEAR(ground->y(), radius * std::sin(t1 * kDeg), 1e-9);
    }
  }
}

// The joints report geometric angle minus zero offset: joint (t1, t2) with
// offsets (o1, o2) looks along azimuth t1 + o1 at t2 + o2 from the vertical.
TEST(LocalisationClosedForm, ZeroOffsetsTurnTheView) {
  const double height_m = 25.0;
  RobotGeometry geometry = plain_geometry(height_m);
  geometry.joint1_zero_offset_deg = 4.0;
  geometry.joint2_zero_offset_deg = -2.5;
  const auto ground = make_localiser(geometry).ground_from_pixel({639.5, 359.5}, {100.0, 50.0});
  ASSERT_TRUE(ground.has_value());
  const double radius = height_m * std::tan(47.5 * kDeg);
  EXPECT_NEAR(ground->x(), radius * std::cos(104.0 * kDeg), 1e-9);
  EXPECT_NEAR(ground->y(), radius * std::sin(104.0 * kDeg), 1e-9);
}

// Right of the image is to the right of the azimuth (clockwise seen from
// above); down the image is nearer the robot.
TEST(LocalisationClosedForm, ImageDirectionsMatchGroundDirections) {
  const GroundLocaliser localiser = make_localiser(plain_geometry(25.0));
  const JointAngles joint{30.0, 60.0};
  const auto centre = localiser.ground_from_pixel({639.5, 359.5}, joint);
  const auto right = localiser.ground_from_pixel({900.0, 359.5}, joint);
  const auto lower = localiser.ground_from_pixel({639.5, 600.0}, joint);
  ASSERT_TRUE(centre && right && lower);
  const Eigen::Vector2d right_of_azimuth{std::sin(30.0 * kDeg), -std::cos(30.0 * kDeg)};
  EXPECT_GT((*right - *centre).dot(right_of_azimuth), 1.0);
  EXPECT_LT(lower->norm(), centre->norm() - 1.0);
}

// A camera moved sideways by d along the nozzle's x sees the principal
// point's ray parallel to the nozzle axis, shifted by d to the right.
TEST(LocalisationClosedForm, SidewaysMountOffsetShiftsTheGroundPoint) {
  const double height_m = 25.0;
  const double t1 = 120.0;
  const double t2 = 55.0;
  RobotGeometry geometry = plain_geometry(height_m);
  geometry.camera_mount.offset_m = {0.05, 0.0, 0.0};
  const auto ground = make_localiser(geometry).ground_from_pixel({639.5, 359.5}, {t1, t2});
  ASSERT_TRUE(ground.has_value());
  const double radius = height_m * std::tan(t2 * kDeg);
  const Eigen::Vector2d expected =
      radius * Eigen::Vector2d{std::cos(t1 * kDeg), std::sin(t1 * kDeg)} +
      0.05 * Eigen::Vector2d{std::sin(t1 * kDeg), -std::cos(t1 * kDeg)};
  EXPECT_NEAR((*ground - expected).norm(), 0.0, 1e-9);
}

// Along the nozzle axis the ray is unchanged; along the nozzle's y (toward
// the robot, in the vertical plane) a parallel ray offset by d meets the
// ground d / cos t2 nearer the robot.
TEST(LocalisationClosedForm, MountOffsetAlongAxisAndAlongY) {
  const double height_m = 25.0;
  const double t1 = -60.0;
  const double t2 = 50.0;
  const Eigen::Vector2d along{std::cos(t1 * kDeg), std::sin(t1 * kDeg)};
  const double radius = height_m * std::tan(t2 * kDeg);

  RobotGeometry axial = plain_geometry(height_m);
  axial.camera_mount.offset_m = {0.0, 0.0, 0.3};
  const auto on_axis = make_localiser(axial).ground_from_pixel({639.5, 359.5}, {t1, t2});
  ASSERT_TRUE(on_axis.has_value());
  EXPECT_NEAR((*on_axis - radius * along).norm(), 0.0, 1e-9);

  RobotGeometry below = plain_geometry(height_m);
  below.camera_mount.offset_m = {0.0, 0.1, 0.0};
  const auto offset = make_localiser(below).ground_from_pixel({639.5, 359.5}, {t1, t2});
  ASSERT_TRUE(offset.has_value());
  EXPECT_NEAR((*offset - (radius - 0.1 / std::cos(t2 * kDeg)) * along).norm(), 0.0, 1e-9);
}

// Positive pitch raises the view: the principal point's ray leaves the
// outlet (L sin t2 out, H - L cos t2 up) at t2 + pitch from the vertical.
TEST(LocalisationClosedForm, PositivePitchRaisesTheView) {
  const double height_m = 25.0;
  const double link_m = 0.6;
  const double t1 = 10.0;
  const double t2 = 45.0;
  for (const double pitch : {-2.0, 1.5, 5.0}) {
    RobotGeometry geometry = plain_geometry(height_m, link_m);
    geometry.camera_mount.pitch_deg = pitch;
    const auto ground = make_localiser(geometry).ground_from_pixel({639.5, 359.5}, {t1, t2});
    ASSERT_TRUE(ground.has_value());
    const double camera_height = height_m - link_m * std::cos(t2 * kDeg);
    const double radius =
        link_m * std::sin(t2 * kDeg) + camera_height * std::tan((t2 + pitch) * kDeg);
    EXPECT_NEAR(ground->x(), radius * std::cos(t1 * kDeg), 1e-9) << pitch;
    EXPECT_NEAR(ground->y(), radius * std::sin(t1 * kDeg), 1e-9) << pitch;
  }
}

// Positive yaw turns the view right: the ray cos(yaw) z + sin(yaw) x
// descends cos(yaw) cos(t2) per unit, so it reaches the ground
// H' tan(yaw) / cos(t2) to the right of the vertical plane of the azimuth.
TEST(LocalisationClosedForm, PositiveYawTurnsTheViewRight) {
  const double height_m = 25.0;
  const double link_m = 0.6;
  const double t1 = 200.0;
  const double t2 = 60.0;
  for (const double yaw : {-3.0, 0.7, 4.0}) {
    RobotGeometry geometry = plain_geometry(height_m, link_m);
    geometry.camera_mount.yaw_deg = yaw;
    const auto ground = make_localiser(geometry).ground_from_pixel({639.5, 359.5}, {t1, t2});
    ASSERT_TRUE(ground.has_value());
    const double camera_height = height_m - link_m * std::cos(t2 * kDeg);
    const double forward = link_m * std::sin(t2 * kDeg) + camera_height * std::tan(t2 * kDeg);
    const double right = camera_height * std::tan(yaw * kDeg) / std::cos(t2 * kDeg);
    const Eigen::Vector2d expected =
        forward * Eigen::Vector2d{std::cos(t1 * kDeg), std::sin(t1 * kDeg)} +
        right * Eigen::Vector2d{std::sin(t1 * kDeg), -std::cos(t1 * kDeg)};
    EXPECT_NEAR((*ground - expected).norm(), 0.0, 1e-9) << yaw;
  }
}

// With the nozzle horizontal (t2 = 90, t1 = 0) the camera axes are x =
// (0,-1,0), y = (0,0,-1), z = (1,0,0). Roll r turns camera x to (cos r,
// sin r, 0) in the nozzle frame, so the pixel on the centre row a
// normalised unit right of centre looks along (1, -a cos r, -a sin r) and
// meets the ground at (L + H / (a sin r), -H / tan r).
TEST(LocalisationClosedForm, RollTurnsTheImageAboutTheOpticalAxis) {
  const double height_m = 25.0;
  const double link_m = 0.6;
  const double roll = 5.0;
  const double a = 0.3;
  RobotGeometry geometry = plain_geometry(height_m, link_m);
  geometry.camera_mount.roll_deg = roll;
  const auto ground =
      make_localiser(geometry).ground_from_pixel({639.5 + 1111.0 * a, 359.5}, {0.0, 90.0});
  ASSERT_TRUE(ground.has_value());
  const double expected_x = link_m + height_m / (a * std::sin(roll * kDeg));
  const double expected_y = -height_m / std::tan(roll * kDeg);
  EXPECT_NEAR(ground->x(), expected_x, 1e-9 * expected_x);
  EXPECT_NEAR(ground->y(), expected_y, 1e-9 * std::abs(expected_y));
}

// The rotation order R = Ry(yaw) Rx(pitch) Rz(roll): the optical axis in the
// nozzle frame is Ry(yaw) Rx(pitch) (0,0,1) = (cos p sin y, -sin p, cos p cos y),
// unlike Rx Ry's (sin y, -sin p cos y, cos p cos y).
TEST(LocalisationClosedForm, MountRotationOrderIsYawPitchRoll) {
  const double height_m = 25.0;
  const double link_m = 0.6;
  const double t1 = 35.0;
  const double t2 = 50.0;
  const double yaw = 20.0;
  const double pitch = 15.0;
  RobotGeometry geometry = plain_geometry(height_m, link_m);
  geometry.camera_mount.yaw_deg = yaw;
  geometry.camera_mount.pitch_deg = pitch;
  geometry.camera_mount.roll_deg = 7.0;  // no effect on the optical axis
  const auto ground = make_localiser(geometry).ground_from_pixel({639.5, 359.5}, {t1, t2});
  ASSERT_TRUE(ground.has_value());

  const double s1 = std::sin(t1 * kDeg), c1 = std::cos(t1 * kDeg);
  const double s2 = std::sin(t2 * kDeg), c2 = std::cos(t2 * kDeg);
  const Eigen::Vector3d x_axis{s1, -c1, 0.0};
  const Eigen::Vector3d y_axis{-c1 * c2, -s1 * c2, -s2};
  const Eigen::Vector3d z_axis{s2 * c1, s2 * s1, -c2};
  const double sp = std::sin(pitch * kDeg), cp = std::cos(pitch * kDeg);
  const double sy = std::sin(yaw * kDeg), cy = std::cos(yaw * kDeg);
  const Eigen::Vector3d ray = cp * sy * x_axis - sp * y_axis + cp * cy * z_axis;
  const Eigen::Vector3d camera = Eigen::Vector3d{0.0, 0.0, height_m} + link_m * z_axis;
  const Eigen::Vector3d hit = camera + (camera.z() / -ray.z()) * ray;
  EXPECT_NEAR(ground->x(), hit.x(), 1e-9);
  EXPECT_NEAR(ground->y(), hit.y(), 1e-9);
}

TEST(LocalisationVisibility, PointsBehindOrBesideTheCameraAreNotInView) {
  const GroundLocaliser localiser = make_localiser(plain_geometry(25.0));
  const JointAngles joint{0.0, 60.0};
  EXPECT_TRUE(localiser.pixel_from_ground({25.0 * std::tan(60.0 * kDeg), 0.0}, joint));
  EXPECT_FALSE(localiser.pixel_from_ground({-30.0, 0.0}, joint));  // behind
  EXPECT_FALSE(localiser.pixel_from_ground({5.0, 40.0}, joint));   // far to the left
  // Behind the camera there is no projection at all.
  EXPECT_FALSE(localiser.project({0.0, 0.0, 30.0}, joint));  // above the pivot
  EXPECT_FALSE(localiser.project({-30.0, 0.0, 0.0}, joint));
  // Beside it there is one, off the sensor: camera x is ground -y here, so
  // the point 40 m to the left projects far left of the image.
  const auto beside = localiser.project({5.0, 40.0, 0.0}, joint);
  ASSERT_TRUE(beside.has_value());
  EXPECT_FALSE(beside->visible);
  EXPECT_LT(beside->pixel_px.x(), -0.5);
  // In view: visible, and the same pixel as pixel_from_ground.
  const Eigen::Vector2d ahead{25.0 * std::tan(55.0 * kDeg), 3.0};
  const auto seen = localiser.project({ahead.x(), ahead.y(), 0.0}, joint);
  ASSERT_TRUE(seen.has_value());
  EXPECT_TRUE(seen->visible);
  EXPECT_EQ(seen->pixel_px, *localiser.pixel_from_ground(ahead, joint));
  // A point 3 m left of ahead lies left of the image centre, and nearer
  // the robot (smaller theta than the axis) lies below it.
  EXPECT_LT(seen->pixel_px.x(), 639.5);
  EXPECT_GT(seen->pixel_px.y(), 359.5);
}

// With k1 = -0.5 the lens polynomial r (1 - 0.5 r^2) peaks at r = 0.816; a
// point at r = 1.2 maps to r_d = 0.336, well on the sensor, but the pixel
// belongs to a nearer ray: the point is not really in view.
TEST(LocalisationVisibility, PointBeyondTheLensFoldIsNotInView) {
  Distortion strong;
  strong.k1 = -0.5;
  const GroundLocaliser localiser = make_localiser(plain_geometry(25.0), test_intrinsics(strong));
  const CameraModel& camera = localiser.camera();
  const Eigen::Vector2d folded = camera.pixel_from_normalised({1.2, 0.0});
  ASSERT_TRUE(camera.contains(folded));
  // The nozzle horizontal along +x: camera x is ground -y, camera z ground +x.
  const JointAngles joint{0.0, 90.0};
  const auto beyond = localiser.project({10.6, -12.0, 25.0}, joint);
  ASSERT_TRUE(beyond.has_value());
  EXPECT_NEAR((beyond->pixel_px - folded).norm(), 0.0, 1e-9);  // on the sensor...
  EXPECT_FALSE(beyond->visible);                               // ...but not seen there
  const auto within = localiser.project({10.6, -3.0, 25.0}, joint);
  ASSERT_TRUE(within.has_value());
  EXPECT_TRUE(within->visible);
}

}  // namespace
}  // namespace firetrack::geometry
