#pragma once
// The two-joint chain from the ground frame to the nozzle and the camera.
//
// Ground frame: origin on the ground below joint 1's axis, z up.
// Joint 1 turns about that vertical axis; theta1 is the azimuth the nozzle
// faces, atan2(y, x). Joint 2's axis is horizontal and meets joint 1's axis
// at height H (the pivot); theta2 is the nozzle's angle from the downward
// vertical (0 straight down, 90 at the horizon). The outlet and the camera
// sit at the end of link 2, L from the pivot along the nozzle axis.
//
// Nozzle frame: z along the jet, x to the right (horizontal), y = z cross x
// (down in the image when the camera is mounted without error). The camera
// frame is the nozzle frame moved by the mounting offset and rotation.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace firetrack::geometry {

// Angles as the joints themselves report and take them (encoder frame).
struct JointAngles {
  double theta1_deg = 0.0;
  double theta2_deg = 0.0;
};

// Where the camera sits against the nozzle. Rotation angles, all small in
// practice: yaw about the nozzle frame's y (positive turns the view right),
// pitch about x (positive raises the view toward the horizon), roll about
// the optical axis; applied as R = Ry(yaw) * Rx(pitch) * Rz(roll).
struct CameraMount {
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double yaw_deg = 0.0;
};

struct RobotGeometry {
  double height_m = 0.0;  // H: pivot above the ground
  double link_m = 0.0;    // L: pivot to outlet and camera
  CameraMount camera_mount;
  // Installation zero errors: geometric angle = joint angle + offset.
  double joint1_zero_offset_deg = 0.0;
  double joint2_zero_offset_deg = 0.0;
};

class RobotKinematics {
 public:
  explicit RobotKinematics(const RobotGeometry& geometry);

  const RobotGeometry& geometry() const { return geometry_; }

  // Between the joints' own angles and the geometric angles of the chain.
  JointAngles geometric_from_joint(const JointAngles& joint) const;
  JointAngles joint_from_geometric(const JointAngles& geometric) const;

  Eigen::Vector3d pivot_position_m() const { return {0.0, 0.0, geometry_.height_m}; }

  // All of these take joint angles, as read from or sent to the axes.
  Eigen::Vector3d nozzle_direction(const JointAngles& joint) const;
  Eigen::Vector3d outlet_position_m(const JointAngles& joint) const;
  // Maps nozzle-frame coordinates to the ground frame.
  Eigen::Isometry3d ground_from_nozzle(const JointAngles& joint) const;
  // Maps camera-frame coordinates (OpenCV: x right, y down, z forward) to
  // the ground frame.
  Eigen::Isometry3d ground_from_camera(const JointAngles& joint) const;

 private:
  RobotGeometry geometry_;
  Eigen::Isometry3d nozzle_from_camera_;
};

}  // namespace firetrack::geometry
