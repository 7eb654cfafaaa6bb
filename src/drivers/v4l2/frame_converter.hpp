#pragma once
// A dequeued buffer's bytes turned into the pixels the vision reads: GREY as
// it lies in the mmap buffer, YUYV's luma plane (IR) or BGR (visible), MJPEG
// decoded to grey or BGR. The converted pixels live in reusable buffers here.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"
#include "firetrack/hal/camera.hpp"

namespace firetrack::drivers::v4l2_detail {

enum class ConversionStatus {
  ok,
  short_buffer,  // fewer bytes than a YUYV/GREY image needs
  corrupt,       // a JPEG that does not decode or decodes to the wrong size
};

struct Conversion {
  ConversionStatus status = ConversionStatus::ok;
  std::string problem;  // why it was dropped, for the log
  const std::uint8_t* data = nullptr;
  int stride_bytes = 0;
  hal::PixelFormat format = hal::PixelFormat::grey8;
  // The pixels were copied out: the buffer can go back to the device now.
  bool copied = false;
};

class FrameConverter {
 public:
  FrameConverter(V4l2PixelFormat format, int width_px, int height_px, int bytes_per_line);

  Conversion convert(const std::uint8_t* bytes, std::size_t bytes_used, bool want_grey);

 private:
  Conversion from_grey(const std::uint8_t* bytes, std::size_t bytes_used) const;
  Conversion from_yuyv(const std::uint8_t* bytes, std::size_t bytes_used, bool want_grey);
  Conversion from_jpeg(const std::uint8_t* bytes, std::size_t bytes_used, bool want_grey);
  std::optional<Conversion> check_size(std::size_t bytes_used) const;

  V4l2PixelFormat format_;
  int width_px_;
  int height_px_;
  int bytes_per_line_;
  // Why no frame of this geometry can be converted safely; empty if it can.
  std::string geometry_problem_;
  cv::Mat grey_;
  cv::Mat bgr_;
};

}  // namespace firetrack::drivers::v4l2_detail
