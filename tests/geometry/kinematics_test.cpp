// RobotKinematics: the conventions of kinematics.hpp, checked against
// directions worked out by hand.

#include "firetrack/geometry/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

RobotGeometry test_geometry() {
  RobotGeometry geometry;
  geometry.height_m = 25.0;
  geometry.link_m = 0.6;
  return geometry;
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance) {
  EXPECT_NEAR((actual - expected).norm(), 0.0, tolerance)
      << "actual (" << actual.transpose() << ") expected (" << expected.transpose() << ")";
}

TEST(Kinematics, NozzleDirectionFollowsTheAngles) {
  const RobotKinematics kinematics(test_geometry());
  expect_near(kinematics.nozzle_direction({0.0, 0.0}), {0.0, 0.0, -1.0}, 1e-15);     // down
  expect_near(kinematics.nozzle_direction({77.0, 0.0}), {0.0, 0.0, -1.0}, 1e-15);    // any t1
  expect_near(kinematics.nozzle_direction({0.0, 90.0}), {1.0, 0.0, 0.0}, 1e-15);     // +x
  expect_near(kinematics.nozzle_direction({90.0, 90.0}), {0.0, 1.0, 0.0}, 1e-15);    // +y
  expect_near(kinematics.nozzle_direction({180.0, 90.0}), {-1.0, 0.0, 0.0}, 1e-15);  // -x
  expect_near(kinematics.nozzle_direction({0.0, 180.0}), {0.0, 0.0, 1.0}, 1e-15);    // up
  const double h = std::sqrt(0.5);
  expect_near(kinematics.nozzle_direction({45.0, 45.0}), {0.5, 0.5, -h}, 1e-15);
}

TEST(Kinematics, OutletIsLinkLengthAlongTheNozzleFromThePivot) {
  const RobotKinematics kinematics(test_geometry());
  expect_near(kinematics.pivot_position_m(), {0.0, 0.0, 25.0}, 0.0);
  expect_near(kinematics.outlet_position_m({0.0, 0.0}), {0.0, 0.0, 24.4}, 1e-12);
  expect_near(kinematics.outlet_position_m({-90.0, 90.0}), {0.0, -0.6, 25.0}, 1e-12);
  // Eq 3: the outlet's height is H - L cos t2.
  EXPECT_NEAR(kinematics.outlet_position_m({30.0, 63.2}).z(), 25.0 - 0.6 * std::cos(63.2 * kDeg),
              1e-12);
}

TEST(Kinematics, ZeroOffsetsAreAddedToTheJointAngles) {
  RobotGeometry geometry = test_geometry();
  geometry.joint1_zero_offset_deg = 2.0;
  geometry.joint2_zero_offset_deg = -1.0;
  const RobotKinematics kinematics(geometry);
  const JointAngles geometric = kinematics.geometric_from_joint({10.0, 40.0});
  EXPECT_DOUBLE_EQ(geometric.theta1_deg, 12.0);
  EXPECT_DOUBLE_EQ(geometric.theta2_deg, 39.0);
  const JointAngles joint = kinematics.joint_from_geometric({12.0, 39.0});
  EXPECT_DOUBLE_EQ(joint.theta1_deg, 10.0);
  EXPECT_DOUBLE_EQ(joint.theta2_deg, 40.0);
  // The chain uses the geometric angles: joint (88, 91) points along +y, level.
  expect_near(kinematics.nozzle_direction({88.0, 91.0}), {0.0, 1.0, 0.0}, 1e-15);
}

// Nozzle frame: z along the jet, x horizontal to the right, y = z cross x.
TEST(Kinematics, NozzleFrameAxes) {
  const RobotKinematics kinematics(test_geometry());
  for (const double t1 : {-150.0, 0.0, 60.0, 135.0}) {
    for (const double t2 : {0.0, 35.0, 70.0, 90.0, 110.0}) {
      const double s1 = std::sin(t1 * kDeg), c1 = std::cos(t1 * kDeg);
      const double s2 = std::sin(t2 * kDeg), c2 = std::cos(t2 * kDeg);
      const Eigen::Isometry3d pose = kinematics.ground_from_nozzle({t1, t2});
      const Eigen::Matrix3d r = pose.linear();
      expect_near(r.col(2), {s2 * c1, s2 * s1, -c2}, 1e-15);
      expect_near(r.col(0), {s1, -c1, 0.0}, 1e-15);
      expect_near(r.col(1), {-c1 * c2, -s1 * c2, -s2}, 1e-15);
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      expect_near(pose.translation(), kinematics.outlet_position_m({t1, t2}), 1e-12);
      // Facing the azimuth, x is to the right: (cos t1, sin t1) cross x < 0.
      EXPECT_LT(c1 * r(1, 0) - s1 * r(0, 0), 0.0);
    }
  }
}

// Camera frame = nozzle frame moved by the mount: R = Ry(yaw) Rx(pitch)
// Rz(roll), matrices written out here.
TEST(Kinematics, CameraMountRotationAndOffset) {
  RobotGeometry geometry = test_geometry();
  const double yaw = 3.0, pitch = -2.0, roll = 5.0;
  geometry.camera_mount.yaw_deg = yaw;
  geometry.camera_mount.pitch_deg = pitch;
  geometry.camera_mount.roll_deg = roll;
  geometry.camera_mount.offset_m = {0.05, -0.12, 0.03};
  const RobotKinematics kinematics(geometry);
  const double cy = std::cos(yaw * kDeg), sy = std::sin(yaw * kDeg);
  const double cp = std::cos(pitch * kDeg), sp = std::sin(pitch * kDeg);
  const double cr = std::cos(roll * kDeg), sr = std::sin(roll * kDeg);
  Eigen::Matrix3d ry, rx, rz;
  ry << cy, 0, sy, 0, 1, 0, -sy, 0, cy;
  rx << 1, 0, 0, 0, cp, -sp, 0, sp, cp;
  rz << cr, -sr, 0, sr, cr, 0, 0, 0, 1;
  const JointAngles joint{40.0, 60.0};
  const Eigen::Isometry3d nozzle = kinematics.ground_from_nozzle(joint);
  const Eigen::Isometry3d camera = kinematics.ground_from_camera(joint);
  EXPECT_NEAR((camera.linear() - nozzle.linear() * ry * rx * rz).norm(), 0.0, 1e-14);
  expect_near(camera.translation(), nozzle * Eigen::Vector3d{0.05, -0.12, 0.03}, 1e-12);
}

TEST(Kinematics, PositivePitchRaisesAndPositiveYawTurnsRight) {
  const JointAngles joint{0.0, 60.0};
  const Eigen::Vector3d axis = RobotKinematics(test_geometry()).nozzle_direction(joint);
  RobotGeometry pitched = test_geometry();
  pitched.camera_mount.pitch_deg = 2.0;
  const Eigen::Vector3d pitched_view =
      RobotKinematics(pitched).ground_from_camera(joint).linear().col(2);
  EXPECT_GT(pitched_view.z(), axis.z());  // nearer the horizon
  EXPECT_NEAR(std::acos(-pitched_view.z()), 62.0 * kDeg, 1e-12);
  RobotGeometry yawed = test_geometry();
  yawed.camera_mount.yaw_deg = 2.0;
  const Eigen::Vector3d yawed_view =
      RobotKinematics(yawed).ground_from_camera(joint).linear().col(2);
  EXPECT_LT(yawed_view.y(), 0.0);  // facing +x, right is -y
}

}  // namespace
}  // namespace firetrack::geometry
