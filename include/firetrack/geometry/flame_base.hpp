#pragma once
// From a flame's base in the image to the centre of what is burning. The
// paper localises the flame's bottom-centre pixel (eq 1 to 7); seen from
// above at a slant, that pixel is the near rim of the burning area, not its
// centre, so water aimed there lands short by half the fire's width. The
// base's outline in the image, where the flame meets the ground, gives
// that width.

#include <Eigen/Core>
#include <span>

#include "firetrack/common/expected.hpp"
#include "firetrack/geometry/localisation.hpp"

namespace firetrack::geometry {

struct FlameBaseEstimate {
  Eigen::Vector2d near_rim_m = Eigen::Vector2d::Zero();  // the bottom-centre pixel's ground point
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();    // the burning area's centre
  double width_m = 0.0;                                  // the base's width across the view
};

// One row of the flame's base across the image's down there (an image row
// when seen at a slant): its two edges, in pixels.
struct FlameBaseRow {
  Eigen::Vector2d left_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d right_px = Eigen::Vector2d::Zero();
};

// bottom_px: the flame's bottom-centre pixel; base_width_px: the flame's
// width in the image at its base. The centre lies half the width behind
// the rim, away from the camera along the ground, assuming a round base.
Expected<FlameBaseEstimate, LocaliseFailure> locate_flame_base(const GroundLocaliser& localiser,
                                                               const Eigen::Vector2d& bottom_px,
                                                               double base_width_px,
                                                               const JointAngles& at_capture);

// From the base's outline: lowest_px, its point farthest down the image's
// down there (where the flame meets the ground nearest the point below the
// camera), and rows, the base's rows from there up. A round base seen at a slant is an ellipse
// whose widest row is its centre's; the rows nearer the camera than that are the ground's (the
// flame above leans and its rows localise beyond the base), so the width is the widest chord of the
// rows up to the centre of the circle the rows below make (the rim plus their widest half chord).
// The first band_rows rows count whatever their depth: a far fire's base is a pixel or two deep,
// its rows each part ground and part flame.
Expected<FlameBaseEstimate, LocaliseFailure> locate_flame_base(const GroundLocaliser& localiser,
                                                               const Eigen::Vector2d& lowest_px,
                                                               std::span<const FlameBaseRow> rows,
                                                               std::size_t band_rows,
                                                               const JointAngles& at_capture);

}  // namespace firetrack::geometry
