#pragma once
// V4L2 pixel format codes: which ones a configured format accepts, and how
// to print one.

#include <cstdint>
#include <string>
#include <vector>

#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"

namespace firetrack::drivers::v4l2_detail {

// In order of preference: mjpeg takes "MJPG" and, from cameras that call it
// so, "JPEG".
std::vector<std::uint32_t> fourccs_for(V4l2PixelFormat format);

// "YUYV"; unprintable codes as hex.
std::string fourcc_text(std::uint32_t fourcc);

}  // namespace firetrack::drivers::v4l2_detail
