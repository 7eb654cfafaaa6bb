#include "firetrack/geometry/kinematics.hpp"

#include <cmath>

#include "firetrack/geometry/angles.hpp"

namespace firetrack::geometry {

namespace {

Eigen::Isometry3d nozzle_from_camera_transform(const CameraMount& mount) {
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(radians_from_degrees(mount.yaw_deg), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(radians_from_degrees(mount.pitch_deg), Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(radians_from_degrees(mount.roll_deg), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  transform.translation() = mount.offset_m;
  return transform;
}

}  // namespace

RobotKinematics::RobotKinematics(const RobotGeometry& geometry)
    : geometry_(geometry),
      nozzle_from_camera_(nozzle_from_camera_transform(geometry.camera_mount)) {}

JointAngles RobotKinematics::geometric_from_joint(const JointAngles& joint) const {
  return {joint.theta1_deg + geometry_.joint1_zero_offset_deg,
          joint.theta2_deg + geometry_.joint2_zero_offset_deg};
}

JointAngles RobotKinematics::joint_from_geometric(const JointAngles& geometric) const {
  return {geometric.theta1_deg - geometry_.joint1_zero_offset_deg,
          geometric.theta2_deg - geometry_.joint2_zero_offset_deg};
}

Eigen::Vector3d RobotKinematics::nozzle_direction(const JointAngles& joint) const {
  const JointAngles geometric = geometric_from_joint(joint);
  const double theta1_rad = radians_from_degrees(geometric.theta1_deg);
  const double theta2_rad = radians_from_degrees(geometric.theta2_deg);
  return {std::sin(theta2_rad) * std::cos(theta1_rad), std::sin(theta2_rad) * std::sin(theta1_rad),
          -std::cos(theta2_rad)};
}

Eigen::Vector3d RobotKinematics::outlet_position_m(const JointAngles& joint) const {
  return pivot_position_m() + geometry_.link_m * nozzle_direction(joint);
}

Eigen::Isometry3d RobotKinematics::ground_from_nozzle(const JointAngles& joint) const {
  const JointAngles geometric = geometric_from_joint(joint);
  const double theta1_rad = radians_from_degrees(geometric.theta1_deg);
  const double theta2_rad = radians_from_degrees(geometric.theta2_deg);
  const double c1 = std::cos(theta1_rad);
  const double s1 = std::sin(theta1_rad);
  const double c2 = std::cos(theta2_rad);
  const double s2 = std::sin(theta2_rad);
  // Columns: the nozzle frame's axes in the ground frame.
  const Eigen::Vector3d z_axis{s2 * c1, s2 * s1, -c2};  // along the jet
  const Eigen::Vector3d x_axis{s1, -c1, 0.0};           // horizontal, to the right
  const Eigen::Vector3d y_axis = z_axis.cross(x_axis);  // toward the robot and down
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear().col(0) = x_axis;
  transform.linear().col(1) = y_axis;
  transform.linear().col(2) = z_axis;
  transform.translation() = pivot_position_m() + geometry_.link_m * z_axis;
  return transform;
}

Eigen::Isometry3d RobotKinematics::ground_from_camera(const JointAngles& joint) const {
  return ground_from_nozzle(joint) * nozzle_from_camera_;
}

}  // namespace firetrack::geometry
