// The world's true camera (its own pose, OpenCV's lens) against the
// controller's chain (RobotKinematics, CameraModel, GroundLocaliser): two
// implementations that must agree where the world is as the controller
// believes it, and differ by what the lens does where it is not.

#include "firetrack/sim/true_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firetrack/geometry/angles.hpp"
#include "firetrack/geometry/localisation.hpp"

namespace firetrack::sim {
namespace {

geometry::CameraIntrinsics intrinsics(const geometry::Distortion& distortion = {}) {
  geometry::CameraIntrinsics in;
  in.width_px = 640;
  in.height_px = 360;
  in.fx_px = 556.6;
  in.fy_px = 550.0;
  in.cx_px = 321.0;
  in.cy_px = 178.0;
  in.distortion = distortion;
  return in;
}

// Installations unlike each other: sim.toml's, and one with every offset,
// zero error and mounting angle at once.
std::vector<geometry::RobotGeometry> installations() {
  geometry::RobotGeometry plain;
  plain.height_m = 25.0;
  plain.link_m = 0.6;
  plain.camera_mount.offset_m = {0.0, 0.3, 0.0};
  plain.camera_mount.pitch_deg = -16.0;
  geometry::RobotGeometry skewed;
  skewed.height_m = 18.0;
  skewed.link_m = 1.1;
  skewed.joint1_zero_offset_deg = 3.5;
  skewed.joint2_zero_offset_deg = -1.2;
  skewed.camera_mount.offset_m = {0.05, 0.25, -0.1};
  skewed.camera_mount.roll_deg = 2.0;
  skewed.camera_mount.pitch_deg = -9.0;
  skewed.camera_mount.yaw_deg = 4.0;
  return {plain, skewed};
}

const std::vector<geometry::JointAngles> kJoints{
    {0.0, 40.0}, {45.0, 60.0}, {-120.0, 72.0}, {170.0, 25.0}, {30.0, 5.0}};

TEST(TrueCamera, ItsPoseIsTheControllersChainsAtZeroError) {
  for (const geometry::RobotGeometry& robot : installations()) {
    const geometry::RobotKinematics kinematics(robot);
    const TrueCamera camera(robot_as_believed(robot), lens_of(intrinsics()));
    for (const geometry::JointAngles& joints : kJoints) {
      const Eigen::Isometry3d expected = kinematics.ground_from_camera(joints);
      const TruePose pose = camera.pose(joints);
      EXPECT_LT((pose.world_from_camera - expected.linear()).norm(), 1e-12);
      EXPECT_LT((pose.centre_m - expected.translation()).norm(), 1e-12);
    }
  }
}

// Both ways, pixel from ground and ground from pixel, over the whole view.
void expect_chains_agree(const geometry::Distortion& distortion, double pixel_tolerance_px,
                         double ground_tolerance_m) {
  int compared = 0;
  for (const geometry::RobotGeometry& robot : installations()) {
    const geometry::GroundLocaliser controller(geometry::RobotKinematics(robot),
                                               geometry::CameraModel(intrinsics(distortion)));
    const TrueCamera camera(robot_as_believed(robot), lens_of(intrinsics(distortion)));
    for (const geometry::JointAngles& joints : kJoints) {
      for (double u = 0.0; u < 640.0; u += 37.0) {
        for (double v = 0.0; v < 360.0; v += 23.0) {
          const auto controller_ground = controller.ground_from_pixel({u, v}, joints);
          const auto true_ground = camera.ground_from_pixel({u, v}, joints);
          ASSERT_EQ(controller_ground.has_value(), true_ground.has_value()) << u << ", " << v;
          if (!true_ground) continue;
          EXPECT_LT((*true_ground - *controller_ground).norm(),
                    ground_tolerance_m * (1.0 + true_ground->norm()))
              << u << ", " << v;
          // And back to the pixel, each its own way.
          const auto controller_pixel = controller.pixel_from_ground(*controller_ground, joints);
          const auto true_pixel = camera.pixel_from_ground(*true_ground, joints);
          ASSERT_TRUE(controller_pixel && true_pixel) << u << ", " << v;
          EXPECT_LT((*true_pixel - *controller_pixel).norm(), pixel_tolerance_px) << u << ", " << v;
          EXPECT_LT((*true_pixel - Eigen::Vector2d(u, v)).norm(), pixel_tolerance_px);
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 500);
}

TEST(TrueCamera, AtZeroErrorItAgreesWithTheControllersChainEverywhereInView) {
  expect_chains_agree({}, 1e-6, 1e-9);
}

TEST(TrueCamera, WithTheSameDistortionBothChainsStillAgree) {
  expect_chains_agree({-0.12, 0.03, 0.0008, -0.0005, 0.0}, 1e-5, 1e-8);
}

TEST(TrueCamera, ARealLensMovesAPixelByItsDistortion) {
  // The controller believes a lens without distortion; the real one has k1.
  const geometry::RobotGeometry robot = installations().front();
  constexpr double kK1 = -0.08;
  const geometry::GroundLocaliser believed{geometry::RobotKinematics(robot),
                                           geometry::CameraModel(intrinsics())};
  const TrueCamera camera(robot_as_believed(robot), lens_of(intrinsics({kK1, 0.0, 0.0, 0.0, 0.0})));
  const geometry::JointAngles joints{45.0, 60.0};
  const geometry::CameraIntrinsics in = intrinsics();
  int compared = 0;
  for (double u = 20.0; u < 640.0; u += 60.0) {
    for (double v = 20.0; v < 360.0; v += 40.0) {
      const auto ground = believed.ground_from_pixel({u, v}, joints);
      if (!ground) continue;
      // The ideal pinhole's normalised point, and where k1 moves it:
      // radially by k1 r^2 of its distance from the centre.
      const Eigen::Vector2d n((u - in.cx_px) / in.fx_px, (v - in.cy_px) / in.fy_px);
      const double r2 = n.squaredNorm();
      const Eigen::Vector2d expected(in.cx_px + in.fx_px * n.x() * (1.0 + kK1 * r2),
                                     in.cy_px + in.fy_px * n.y() * (1.0 + kK1 * r2));
      const auto seen = camera.pixel_from_ground(*ground, joints);
      ASSERT_TRUE(seen) << u << ", " << v;
      EXPECT_LT((*seen - expected).norm(), 1e-6) << u << ", " << v;
      ++compared;
    }
  }
  EXPECT_GT(compared, 30);
  // At the image's corner that is pixels, not a rounding: the test could fail.
  const auto corner_ground = believed.ground_from_pixel({20.0, 340.0}, joints);
  ASSERT_TRUE(corner_ground);
  const auto corner = camera.pixel_from_ground(*corner_ground, joints);
  ASSERT_TRUE(corner);
  EXPECT_GT((*corner - Eigen::Vector2d(20.0, 340.0)).norm(), 10.0);
}

TEST(TrueCamera, WhatIsNotInViewHasNoPixelAndTheSkyNoGround) {
  const geometry::RobotGeometry robot = installations().front();
  const TrueCamera camera(robot_as_believed(robot), lens_of(intrinsics()));
  const geometry::JointAngles joints{0.0, 60.0};
  EXPECT_FALSE(camera.pixel_from_ground({-30.0, 0.0}, joints)) << "behind the camera";
  EXPECT_FALSE(camera.pixel_from_ground({40.0, 60.0}, joints)) << "off the sensor";
  EXPECT_TRUE(camera.pixel_from_ground({35.0, 0.0}, joints));
  // Looking up to the horizon, the top rows see the sky.
  EXPECT_FALSE(camera.ground_from_pixel({320.0, 0.0}, {0.0, 110.0}));
}

TEST(TrueCamera, TheWorldsCameraIsTheBelievedOneWithTheScenariosErrors) {
  Scenario scenario;
  scenario.robot.theta1_zero_error_deg = 0.4;
  scenario.robot.theta2_zero_error_deg = -0.7;
  scenario.camera.mount_error_deg = {0.3, 0.5, -0.2};
  const geometry::RobotGeometry believed = installations().front();
  geometry::RobotGeometry real = believed;
  real.joint1_zero_offset_deg += 0.4;
  real.joint2_zero_offset_deg += -0.7;
  real.camera_mount.roll_deg += 0.3;
  real.camera_mount.pitch_deg += 0.5;
  real.camera_mount.yaw_deg += -0.2;
  geometry::CameraIntrinsics in;
  in.width_px = scenario.camera.width;
  in.height_px = scenario.camera.height;
  in.fx_px = in.fy_px = 0.5 * scenario.camera.width /
                        std::tan(geometry::radians_from_degrees(0.5 * scenario.camera.hfov_deg));
  in.cx_px = 0.5 * (scenario.camera.width - 1);
  in.cy_px = 0.5 * (scenario.camera.height - 1);
  const geometry::GroundLocaliser controller{geometry::RobotKinematics(real),
                                             geometry::CameraModel(in)};
  const TrueCamera camera(true_robot(scenario, believed), true_lens(scenario.camera));
  for (const geometry::JointAngles& joints : kJoints) {
    const auto ground = controller.ground_from_pixel({300.0, 200.0}, joints);
    if (!ground) continue;
    const auto pixel = camera.pixel_from_ground(*ground, joints);
    ASSERT_TRUE(pixel);
    EXPECT_LT((*pixel - Eigen::Vector2d(300.0, 200.0)).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace firetrack::sim
