#pragma once
// The simulated world's true camera, computed in the simulator and not by
// the controller's geometry: the camera's pose from the true robot with the
// simulator's own rotations, and the lens through OpenCV's projectPoints
// and undistortPoints, so that a mistake shared by the controller's model
// and the world's truth cannot hide. The hil tests and the harness score
// pixels with it; tests/sim/true_camera_test.cpp holds it to the
// controller's chain at zero error.

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>

#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack::sim {

// The true robot: where joint 2's axis is, the link, each joint's true
// zero, and how the camera really sits on the nozzle. Plain numbers; the
// geometry's structs only say where they come from.
struct TrueRobot {
  double height_m = 25.0;
  double link_m = 0.6;
  // The geometric angle is the joint's angle plus this.
  double joint1_zero_deg = 0.0;
  double joint2_zero_deg = 0.0;
  // The camera against the nozzle frame (x right, y down the view, z along
  // the jet): its offset, and its rotation, applied yaw about y, then pitch
  // about x, then roll about the optical axis (the configuration's convention).
  Eigen::Vector3d camera_offset_m = Eigen::Vector3d::Zero();
  double camera_roll_deg = 0.0;
  double camera_pitch_deg = 0.0;
  double camera_yaw_deg = 0.0;
};

// The installation as the controller believes it, as plain numbers.
TrueRobot robot_as_believed(const geometry::RobotGeometry& believed);
// The believed installation with the scenario's errors: the true one.
TrueRobot true_robot(const Scenario& scenario, const geometry::RobotGeometry& believed);

// The true lens as OpenCV describes one.
struct TrueLens {
  cv::Size size{640, 360};
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  std::array<double, 5> distortion{0.0, 0.0, 0.0, 0.0, 0.0};  // k1 k2 p1 p2 k3
};

// The scenario's camera: square pixels, the principal point at the centre,
// the focal length from the horizontal field.
TrueLens true_lens(const ScenarioCamera& camera);
TrueLens lens_of(const geometry::CameraIntrinsics& intrinsics);

// Where the camera is: its axes in the world (columns) and its optical centre.
struct TruePose {
  Eigen::Matrix3d world_from_camera = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
};

class TrueCamera {
 public:
  TrueCamera(const TrueRobot& robot, const TrueLens& lens);

  // The pose at the joints' true angles.
  TruePose pose(const geometry::JointAngles& joints) const;

  // A world point's pixel, or nullopt where it is not in view: behind the
  // camera, off the sensor, or so far outside the lens's field that its
  // distortion polynomial folds the point back onto the sensor.
  std::optional<Eigen::Vector2d> pixel_from_world(const Eigen::Vector3d& point_m,
                                                  const geometry::JointAngles& joints) const;
  std::optional<Eigen::Vector2d> pixel_from_ground(const Eigen::Vector2d& ground_m,
                                                   const geometry::JointAngles& joints) const {
    return pixel_from_world({ground_m.x(), ground_m.y(), 0.0}, joints);
  }
  // The ground point a pixel sees, or nullopt: at or above the horizon, or
  // where the lens's distortion has no inverse.
  std::optional<Eigen::Vector2d> ground_from_pixel(const Eigen::Vector2d& pixel_px,
                                                   const geometry::JointAngles& joints) const;

  // Through the lens alone: undistorted normalised coordinates (x/z, y/z)
  // to pixels, and back (nullopt where undistortion does not come back to
  // the pixel). Many at once for speed.
  void pixels_from_normalised(const std::vector<cv::Point3d>& rays,
                              std::vector<cv::Point2d>& pixels) const;
  std::optional<Eigen::Vector2d> normalised_from_pixel(const Eigen::Vector2d& pixel_px) const;

  const TrueRobot& robot() const { return robot_; }
  const TrueLens& lens() const { return lens_; }

 private:
  TrueRobot robot_;
  TrueLens lens_;
  Eigen::Matrix3d nozzle_from_camera_;
};

}  // namespace firetrack::sim
