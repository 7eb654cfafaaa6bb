#pragma once
// A cv::Mat header over a hal::Frame's pixels, without a copy.

#include <opencv2/core.hpp>

#include "firetrack/hal/camera.hpp"

namespace firetrack::control {

inline cv::Mat frame_view(const hal::Frame& frame) {
  const int type = frame.format == hal::PixelFormat::grey8 ? CV_8UC1 : CV_8UC3;
  // The detectors only read: the const_cast lets cv::Mat wrap the driver's
  // buffer without a copy.
  return cv::Mat(frame.height_px, frame.width_px, type, const_cast<std::uint8_t*>(frame.data),
                 static_cast<std::size_t>(frame.stride_bytes));
}

}  // namespace firetrack::control
