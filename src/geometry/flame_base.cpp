#include "firetrack/geometry/flame_base.hpp"

#include <algorithm>
#include <array>

namespace firetrack::geometry {

Expected<FlameBaseEstimate, LocaliseFailure> locate_flame_base(const GroundLocaliser& localiser,
                                                               const Eigen::Vector2d& bottom_px,
                                                               double base_width_px,
                                                               const JointAngles& at_capture) {
  const double half_px = 0.5 * std::max(base_width_px, 0.0);
  const std::array<FlameBaseRow, 1> row{FlameBaseRow{bottom_px - Eigen::Vector2d(half_px, 0.0),
                                                     bottom_px + Eigen::Vector2d(half_px, 0.0)}};
  return locate_flame_base(localiser, bottom_px, row, 1, at_capture);
}

Expected<FlameBaseEstimate, LocaliseFailure> locate_flame_base(const GroundLocaliser& localiser,
                                                               const Eigen::Vector2d& lowest_px,
                                                               std::span<const FlameBaseRow> rows,
                                                               std::size_t band_rows,
                                                               const JointAngles& at_capture) {
  const auto rim = localiser.ground_from_pixel(lowest_px, at_capture);
  if (!rim) return unexpected(rim.error());
  FlameBaseEstimate estimate;
  estimate.near_rim_m = *rim;
  estimate.centre_m = *rim;
  const Eigen::Vector3d camera_m =
      localiser.kinematics().ground_from_camera(at_capture).translation();
  Eigen::Vector2d away = *rim - camera_m.head<2>();
  const bool below_camera = away.norm() < 1e-6;  // straight below: no near rim
  if (!below_camera) away.normalize();
  // The widest chord of the base's near half, both ends on the ground.
  // Where an end cannot be localised that row is left out.
  double radius_m = -1.0;
  std::size_t row_index = 0;
  for (const FlameBaseRow& row : rows) {
    const bool in_band = row_index++ < band_rows;
    const auto left = localiser.ground_from_pixel(row.left_px, at_capture);
    const auto right = localiser.ground_from_pixel(row.right_px, at_capture);
    if (!left || !right) continue;
    const double half_chord_m = 0.5 * (*right - *left).norm();
    const double behind_rim_m = below_camera ? 0.0 : (0.5 * (*left + *right) - *rim).dot(away);
    // Past the centre of the circle the rows so far make: its far half is
    // hidden behind the flame, whose rows are no longer the ground's.
    if (!in_band && radius_m >= 0.0 && behind_rim_m > radius_m) break;
    radius_m = std::max(radius_m, half_chord_m);
  }
  if (radius_m < 0.0) return estimate;
  estimate.width_m = 2.0 * radius_m;
  if (below_camera) return estimate;
  estimate.centre_m = *rim + radius_m * away;
  return estimate;
}

}  // namespace firetrack::geometry
