#pragma once
// Whether a frame the camera delivered can be used at all, before any
// state looks at it. Its header must fit the calibrated camera: a frame of
// another size would put every pixel in the wrong place on the ground, and
// a stride shorter than a row, or no pixels, would be read out of bounds.
// Its content must not be a torn transfer (vision's `corrupted` verdict).
// A scene the camera sees badly (blinded, too dark) is not the camera's
// fault and passes: the detectors judge it.

#include <opencv2/core/mat.hpp>
#include <string>

#include "firetrack/hal/camera.hpp"
#include "firetrack/vision/frame_quality.hpp"

namespace firetrack::control {

enum class FrameFault {
  none,
  header,   // the header does not fit the camera or its buffer: never read the pixels
  content,  // torn: the pixels can be read, but part of the frame is missing
};

struct FrameCheckResult {
  FrameFault fault = FrameFault::none;
  std::string problem;  // empty when none
};

class FrameCheck {
 public:
  // `ir_limits` and `visible_limits`: the detectors' own, for frames taken
  // with the IR filter in and out.
  FrameCheck(int width_px, int height_px, const vision::FrameQualityLimits& ir_limits,
             const vision::FrameQualityLimits& visible_limits);

  // Allocates only for a frame that fails (its problem's text).
  FrameCheckResult check(const hal::Frame& frame);

 private:
  bool torn(const hal::Frame& frame);

  int width_px_;
  int height_px_;
  vision::FrameQualityLimits ir_limits_;
  vision::FrameQualityLimits visible_limits_;
  cv::Mat reduced_;  // every other pixel of every other row, grey
  vision::GreyStatistics statistics_;
};

}  // namespace firetrack::control
