#pragma once
// Pixel <-> ground point through the camera on link 2 (paper eq 1 to 7).

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "firetrack/common/expected.hpp"
#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/kinematics.hpp"

namespace firetrack::geometry {

enum class LocaliseFailure {
  undistortion_failed,  // the pixel lies where the lens model cannot be inverted
  at_or_above_horizon,  // the pixel's ray never meets the ground in front of the camera
  camera_not_above_ground,
};

std::string_view describe(LocaliseFailure failure);

// Where a point falls on the image plane: the pixel (possibly off the
// sensor) and whether the camera actually sees it there.
struct Projection {
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
  bool visible = false;
};

class GroundLocaliser {
 public:
  GroundLocaliser(const RobotKinematics& kinematics, const CameraModel& camera);

  // The ground point (z = 0) seen at a pixel, given the joint angles at the
  // frame's capture.
  Expected<Eigen::Vector2d, LocaliseFailure> ground_from_pixel(const Eigen::Vector2d& pixel_px,
                                                               const JointAngles& at_capture) const;

  // The pixel where a ground point appears, or nullopt where it is not in
  // view (behind the camera or off the sensor).
  std::optional<Eigen::Vector2d> pixel_from_ground(const Eigen::Vector2d& ground_m,
                                                   const JointAngles& at_capture) const;

  // Any point in the ground frame onto the image; nullopt where it lies
  // behind the camera. visible is false off the sensor, and where the lens
  // model folds a point far outside its field back onto the sensor.
  std::optional<Projection> project(const Eigen::Vector3d& point_m,
                                    const JointAngles& at_capture) const;

  const RobotKinematics& kinematics() const { return kinematics_; }
  const CameraModel& camera() const { return camera_; }

 private:
  RobotKinematics kinematics_;
  CameraModel camera_;
};

// Eq 4 and 5 as the paper states them, in the paper's camera frame, for a
// camera mounted without error: (dm, dn) is the image offset from the centre
// in metres (eq 2, dn positive down the image), f the focal length in
// metres, camera_height_m H' of eq 3. Returns the ray's point (X, Y, Z) in
// the camera frame. Eq 5 divides by dm; this form scales the ray instead, so
// it stays exact on the centre column (dm = 0). Used as a cross-check of the
// general localiser in the tests and documented in docs/algorithms.md.
Expected<Eigen::Vector3d, LocaliseFailure> paper_camera_point_from_offset(double dm_m, double dn_m,
                                                                          double focal_length_m,
                                                                          double camera_height_m,
                                                                          double theta20_deg);

}  // namespace firetrack::geometry
