#pragma once
// From the bottom-centre of a flame in the image to the centre of what is
// burning. The paper localises the flame's bottom-centre pixel (eq 1 to 7);
// seen from above at a slant, that pixel is the near rim of the burning
// area, not its centre, so water aimed there lands short by half the fire's
// width. The base's width in the image gives that half width.

#include <Eigen/Core>

#include "firetrack/common/expected.hpp"
#include "firetrack/geometry/localisation.hpp"

namespace firetrack::geometry {

struct FlameBaseEstimate {
  Eigen::Vector2d near_rim_m = Eigen::Vector2d::Zero();  // the bottom-centre pixel's ground point
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();    // the burning area's centre
  double width_m = 0.0;                                  // the base's width across the view
};

// bottom_px: the flame's bottom-centre pixel; base_width_px: the flame's
// width in the image at its base. The centre lies half the width behind
// the rim, away from the camera along the ground, assuming a round base.
Expected<FlameBaseEstimate, LocaliseFailure> locate_flame_base(const GroundLocaliser& localiser,
                                                               const Eigen::Vector2d& bottom_px,
                                                               double base_width_px,
                                                               const JointAngles& at_capture);

}  // namespace firetrack::geometry
