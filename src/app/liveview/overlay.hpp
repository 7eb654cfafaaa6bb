#pragma once
// Draws what the controller saw onto a copy of the frame, for the stream:
// flame candidates on IR frames; the jet, its landing point, the splash
// and the predicted nozzle on visible ones; a caption with the state.

#include <opencv2/core/mat.hpp>

#include "cycle_copy.hpp"

namespace firetrack::app::liveview {

// `canvas` becomes a BGR copy of copy.pixels with the marks drawn; its
// buffer is reused while the frame size stays the same. A copy without
// pixels leaves `canvas` empty.
void draw_overlay(const CycleCopy& copy, cv::Mat& canvas);

}  // namespace firetrack::app::liveview
