#include "firetrack/geometry/localisation.hpp"

#include <cmath>

#include "firetrack/geometry/angles.hpp"

namespace firetrack::geometry {

namespace {

// A ray meets the ground only where its downward component is at least
// this share of its length: the intersection then lies at most a million
// camera heights away, so a pixel near the horizon never yields a huge or
// infinite point.
constexpr double kMinDescent = 1e-6;
// Points closer than this in front of the camera are not in view.
constexpr double kMinDepthM = 1e-6;

}  // namespace

std::string_view describe(LocaliseFailure failure) {
  switch (failure) {
    case LocaliseFailure::undistortion_failed:
      return "the pixel lies outside the range where the lens distortion can be inverted";
    case LocaliseFailure::at_or_above_horizon:
      return "the pixel is at or above the horizon: its ray does not meet the ground";
    case LocaliseFailure::camera_not_above_ground:
      return "the camera is not above the ground";
  }
  return "unknown localisation failure";
}

GroundLocaliser::GroundLocaliser(const RobotKinematics& kinematics, const CameraModel& camera)
    : kinematics_(kinematics), camera_(camera) {}

Expected<Eigen::Vector2d, LocaliseFailure> GroundLocaliser::ground_from_pixel(
    const Eigen::Vector2d& pixel_px, const JointAngles& at_capture) const {
  // Eq 1 and 2: the pixel's offset from the principal point, as a ray
  // direction in the camera frame (normalised so that Z = 1).
  const std::optional<Eigen::Vector2d> normalised = camera_.normalised_from_pixel(pixel_px);
  if (!normalised) return unexpected(LocaliseFailure::undistortion_failed);
  const Eigen::Isometry3d ground_from_camera = kinematics_.ground_from_camera(at_capture);
  const Eigen::Vector3d camera_centre = ground_from_camera.translation();
  // Eq 3: the camera's height above the ground, H' = H - L cos(theta20)
  // when it sits on the nozzle axis; the mounting offset is included here.
  const double camera_height_m = camera_centre.z();
  if (!(camera_height_m > 0.0)) return unexpected(LocaliseFailure::camera_not_above_ground);

  const Eigen::Vector3d ray_camera{normalised->x(), normalised->y(), 1.0};
  const Eigen::Vector3d ray_ground = ground_from_camera.linear() * ray_camera;
  // Eq 4 and 5 scale the ray so that it descends H'; the divisor in eq 4,
  // cos(theta20 - atan(dn/f)) * sqrt(f^2 + dn^2), is the ray's downward
  // component, here taken from the rotated ray so that mounting roll and
  // yaw are exact too.
  const double descent = -ray_ground.z();
  if (!(descent > kMinDescent * ray_ground.norm())) {
    return unexpected(LocaliseFailure::at_or_above_horizon);
  }
  const double ray_scale = camera_height_m / descent;
  // Eq 6 and 7: the point in the ground frame; z is 0 by construction.
  const Eigen::Vector3d ground_point = camera_centre + ray_scale * ray_ground;
  return Eigen::Vector2d{ground_point.x(), ground_point.y()};
}

std::optional<Projection> GroundLocaliser::project(const Eigen::Vector3d& point_m,
                                                   const JointAngles& at_capture) const {
  const Eigen::Vector3d point_camera =
      kinematics_.ground_from_camera(at_capture).inverse() * point_m;
  if (!(point_camera.z() > kMinDepthM)) return std::nullopt;
  // Eq 1 with f = 1, then the lens model and the intrinsics.
  const Eigen::Vector2d normalised{point_camera.x() / point_camera.z(),
                                   point_camera.y() / point_camera.z()};
  Projection projection;
  projection.pixel_px = camera_.pixel_from_normalised(normalised);
  projection.visible = camera_.contains(projection.pixel_px);
  if (projection.visible) {
    // Far outside the lens's field the distortion polynomial folds back
    // onto the sensor; such a point is not really in view.
    const std::optional<Eigen::Vector2d> back = camera_.normalised_from_pixel(projection.pixel_px);
    projection.visible =
        back.has_value() && (*back - normalised).norm() <= 1e-9 * (1.0 + normalised.norm());
  }
  return projection;
}

std::optional<Eigen::Vector2d> GroundLocaliser::pixel_from_ground(
    const Eigen::Vector2d& ground_m, const JointAngles& at_capture) const {
  const std::optional<Projection> projection =
      project({ground_m.x(), ground_m.y(), 0.0}, at_capture);
  if (!projection || !projection->visible) return std::nullopt;
  return projection->pixel_px;
}

Expected<Eigen::Vector3d, LocaliseFailure> paper_camera_point_from_offset(double dm_m, double dn_m,
                                                                          double focal_length_m,
                                                                          double camera_height_m,
                                                                          double theta20_deg) {
  if (!(camera_height_m > 0.0)) return unexpected(LocaliseFailure::camera_not_above_ground);
  const double in_plane_length_m = std::hypot(focal_length_m, dn_m);
  // The ray's angle from the downward vertical within the camera's vertical
  // plane: down the image (dn > 0) is nearer the robot.
  const double ray_angle_rad = radians_from_degrees(theta20_deg) - std::atan(dn_m / focal_length_m);
  const double descent_m = std::cos(ray_angle_rad) * in_plane_length_m;
  if (!(descent_m > kMinDescent * std::hypot(in_plane_length_m, dm_m))) {
    return unexpected(LocaliseFailure::at_or_above_horizon);
  }
  const double ray_scale = camera_height_m / descent_m;
  // Eq 4 gives X = ray_scale * dm (the paper's sign follows its own axes);
  // eq 5's Y = X dn / dm and Z = f X / dm are ray_scale * dn and ray_scale * f.
  return Eigen::Vector3d{ray_scale * dm_m, ray_scale * dn_m, ray_scale * focal_length_m};
}

}  // namespace firetrack::geometry
