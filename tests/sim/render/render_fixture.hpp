#pragma once
// The true robot and camera the renderer's tests share: H = 25 m, L = 0.6 m,
// a 60 degree horizontal field, and joint angles that look at a ground point.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>

#include "firetrack/geometry/angles.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "firetrack/sim/true_camera.hpp"

namespace firetrack::sim::test {

inline constexpr double kHeightM = 25.0;
inline constexpr double kLinkM = 0.6;
inline constexpr double kHfovDeg = 60.0;

inline geometry::GroundLocaliser make_truth(cv::Size size, const geometry::CameraMount& mount = {},
                                            const geometry::Distortion& distortion = {}) {
  geometry::RobotGeometry robot;
  robot.height_m = kHeightM;
  robot.link_m = kLinkM;
  robot.camera_mount = mount;
  geometry::CameraIntrinsics in;
  in.fx_px = 0.5 * size.width / std::tan(geometry::radians_from_degrees(0.5 * kHfovDeg));
  in.fy_px = in.fx_px;
  in.cx_px = 0.5 * (size.width - 1);
  in.cy_px = 0.5 * (size.height - 1);
  in.width_px = size.width;
  in.height_px = size.height;
  in.distortion = distortion;
  return geometry::GroundLocaliser(geometry::RobotKinematics(robot), geometry::CameraModel(in));
}

// The same robot and lens as the world's true camera, which the renderer
// draws through (its own pose, OpenCV's lens): the tests check what it drew
// against the controller's chain.
inline TrueCamera camera_of(const geometry::GroundLocaliser& truth) {
  return TrueCamera(robot_as_believed(truth.kinematics().geometry()),
                    lens_of(truth.camera().intrinsics()));
}

// The line of sight from the pivot to a ground point (eq 8 without the
// elevation compensation).
inline geometry::JointAngles look_at(const Eigen::Vector2d& target_m) {
  return {geometry::degrees_from_radians(std::atan2(target_m.y(), target_m.x())),
          geometry::degrees_from_radians(std::atan(target_m.norm() / kHeightM))};
}

}  // namespace firetrack::sim::test
