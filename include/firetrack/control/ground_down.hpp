#pragma once
// Which way is down in a frame, from the camera's pose at its capture: the
// flame detector measures a flame's base at the blob's end this way (see
// vision::ImageDown).

#include "firetrack/geometry/localisation.hpp"
#include "firetrack/vision/flame_detector.hpp"

namespace firetrack::control {

class GroundDown final : public vision::ImageDown {
 public:
  // The localiser is kept by reference: the object lives for one detection.
  GroundDown(const geometry::GroundLocaliser& localiser, const geometry::JointAngles& at_capture)
      : localiser_(localiser), at_capture_(at_capture) {}

  // From the image of a point a metre above the ground point seen at the
  // pixel to that ground point's; nullopt where the pixel sees no ground.
  std::optional<cv::Point2d> at(const cv::Point2d& pixel_px) const override;

 private:
  const geometry::GroundLocaliser& localiser_;
  geometry::JointAngles at_capture_;
};

}  // namespace firetrack::control
