#include "firetrack/control/ground_down.hpp"

namespace firetrack::control {

std::optional<cv::Point2d> GroundDown::at(const cv::Point2d& pixel_px) const {
  const auto ground = localiser_.ground_from_pixel({pixel_px.x, pixel_px.y}, at_capture_);
  if (!ground) return std::nullopt;
  const auto on_ground = localiser_.project({ground->x(), ground->y(), 0.0}, at_capture_);
  const auto above = localiser_.project({ground->x(), ground->y(), 1.0}, at_capture_);
  if (!on_ground || !above) return std::nullopt;
  const Eigen::Vector2d down = on_ground->pixel_px - above->pixel_px;
  return cv::Point2d(down.x(), down.y());
}

}  // namespace firetrack::control
