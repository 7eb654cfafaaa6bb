#include "firetrack/geometry/flame_base.hpp"

#include <algorithm>

namespace firetrack::geometry {

Expected<FlameBaseEstimate, LocaliseFailure> locate_flame_base(const GroundLocaliser& localiser,
                                                               const Eigen::Vector2d& bottom_px,
                                                               double base_width_px,
                                                               const JointAngles& at_capture) {
  const auto rim = localiser.ground_from_pixel(bottom_px, at_capture);
  if (!rim) return unexpected(rim.error());
  FlameBaseEstimate estimate;
  estimate.near_rim_m = *rim;
  estimate.centre_m = *rim;
  // The width along the image row through the base: both ends on the
  // ground. Where an end cannot be localised the rim is the best estimate.
  const double half_px = 0.5 * std::max(base_width_px, 0.0);
  const auto left =
      localiser.ground_from_pixel(bottom_px - Eigen::Vector2d(half_px, 0.0), at_capture);
  const auto right =
      localiser.ground_from_pixel(bottom_px + Eigen::Vector2d(half_px, 0.0), at_capture);
  if (!left || !right) return estimate;
  estimate.width_m = (*right - *left).norm();
  const Eigen::Vector3d camera_m =
      localiser.kinematics().ground_from_camera(at_capture).translation();
  Eigen::Vector2d away = *rim - camera_m.head<2>();
  if (away.norm() < 1e-6) return estimate;  // straight below the camera: no near rim
  away.normalize();
  estimate.centre_m = *rim + 0.5 * estimate.width_m * away;
  return estimate;
}

}  // namespace firetrack::geometry
