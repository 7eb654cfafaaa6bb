#include "landing_ridge_seeds.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "landing_ridge.hpp"

namespace firetrack::vision::detail {

namespace {

bool inside(const cv::Mat& image, const cv::Point2d& p, double margin) {
  return p.x >= margin && p.y >= margin && p.x <= image.cols - 1 - margin &&
         p.y <= image.rows - 1 - margin;
}

// The unit directions at one sample a pixel along the arc of radius_px,
// from angle 0 on.
void fill_directions(double radius_px, std::vector<cv::Point2d>& directions) {
  const double step = 1.0 / radius_px;
  const auto count = static_cast<std::size_t>(2.0 * std::numbers::pi / step);
  directions.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double angle = static_cast<double>(k) * step;
    directions[k] = {std::cos(angle), std::sin(angle)};
  }
}

}  // namespace

void find_ridge_seeds(const cv::Mat& grey, const cv::Point2d& nozzle_px,
                      const RidgeSeedSettings& settings, RidgeSeedBuffers& buffers,
                      std::vector<RidgeSeed>& seeds) {
  seeds.clear();
  if (grey.empty() || grey.type() != CV_8UC1) return;
  const double margin = settings.side_offset_px + 1.0;
  std::vector<double>& heights = buffers.heights;
  for (std::size_t arc = 0; arc < settings.arc_radii_px.size(); ++arc) {
    const double radius_px = settings.arc_radii_px[arc];
    if (!(radius_px > 0.0)) continue;
    std::vector<cv::Point2d>& directions = buffers.directions[arc];
    if (buffers.direction_radii_px[arc] != radius_px) {
      fill_directions(radius_px, directions);
      buffers.direction_radii_px[arc] = radius_px;
    }
    // One sample a pixel along the arc; the ridge across the arc is the
    // crest's height for the outward direction (its sides lie along the arc).
    heights.assign(directions.size(), -1e9);
    for (std::size_t k = 0; k < directions.size(); ++k) {
      const cv::Point2d p = nozzle_px + radius_px * directions[k];
      if (!inside(grey, p, margin)) continue;
      heights[k] = ridge_height(grey, p, directions[k], settings.side_offset_px);
    }
    // The highest crests, each the highest within a side offset of it.
    const auto separation = static_cast<std::ptrdiff_t>(std::ceil(settings.side_offset_px));
    for (int pick = 0; pick < settings.seeds_per_arc; ++pick) {
      const auto best = std::max_element(heights.begin(), heights.end());
      if (best == heights.end() || *best < settings.min_ridge_grey) break;
      const auto index = std::distance(heights.begin(), best);
      const cv::Point2d& outward = directions[static_cast<std::size_t>(index)];
      seeds.push_back({nozzle_px + radius_px * outward, outward, *best});
      const auto size = static_cast<std::ptrdiff_t>(heights.size());
      for (std::ptrdiff_t k = index - separation; k <= index + separation; ++k) {
        heights[static_cast<std::size_t>(((k % size) + size) % size)] = -1e9;
      }
    }
  }
}

}  // namespace firetrack::vision::detail
