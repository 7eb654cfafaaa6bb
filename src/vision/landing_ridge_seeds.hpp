#pragma once
// Where a far jet's water first shows (issue 18.6): a jet sent far rises
// over the horizon and comes down far away, so near its nozzle it crosses
// the sky, where it is as bright as the sky or darker, and it shows as a
// ridge only over the ground, hundreds of pixels on. Seen from behind its
// nozzle it runs away from it, so it crosses every arc about the nozzle
// once, across the arc. The seeds are the highest ridges across such arcs.
// Internal to the landing detector.

#include <array>
#include <opencv2/core.hpp>
#include <vector>

namespace firetrack::vision::detail {

struct RidgeSeedSettings {
  std::array<double, 4> arc_radii_px{};  // the arcs about the nozzle (0: none), nearest first
  double side_offset_px = 16.0;          // the ridge's sides, either side of it along the arc
  double min_ridge_grey = 20.0;          // a seed's crest at least this far above both sides
  int seeds_per_arc = 1;                 // the highest crests of an arc, at most
};

struct RidgeSeed {
  cv::Point2d point_px;
  cv::Point2d outward{0, 0};  // the unit direction from the nozzle to the seed
  double ridge_grey = 0.0;
};

// Scratch kept between frames: the ridge's heights along one arc, and each
// arc's unit directions from the nozzle, one a pixel along it (the same for
// every frame of a size, so worked out once).
struct RidgeSeedBuffers {
  std::vector<double> heights;
  std::array<double, 4> direction_radii_px{};
  std::array<std::vector<cv::Point2d>, 4> directions;
};

// The seeds on each arc in turn (within the frame), highest first on each.
// seeds is cleared and refilled.
void find_ridge_seeds(const cv::Mat& grey, const cv::Point2d& nozzle_px,
                      const RidgeSeedSettings& settings, RidgeSeedBuffers& buffers,
                      std::vector<RidgeSeed>& seeds);

}  // namespace firetrack::vision::detail
