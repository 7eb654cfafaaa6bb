#include "frame_converter.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace firetrack::drivers::v4l2_detail {

namespace {

Conversion dropped(ConversionStatus status, std::string problem) {
  Conversion conversion;
  conversion.status = status;
  conversion.problem = std::move(problem);
  return conversion;
}

Conversion view_of(const cv::Mat& image, bool copied) {
  Conversion conversion;
  conversion.data = image.ptr<std::uint8_t>();
  conversion.stride_bytes = static_cast<int>(image.step);
  conversion.format = image.channels() == 1 ? hal::PixelFormat::grey8 : hal::PixelFormat::bgr8;
  conversion.copied = copied;
  return conversion;
}

// A JPEG cut short still decodes (libjpeg fills the rest with grey), so
// the markers are checked first: SOI at the start and an EOI, past whatever
// padding the camera left after it. Returns the JPEG's length up to its EOI,
// or 0 where a marker is missing. FF D9 cannot occur inside the compressed
// data, where a 0xFF byte is always followed by 0x00.
std::size_t jpeg_length(const std::uint8_t* bytes, std::size_t size) {
  if (size < 4 || bytes[0] != 0xFF || bytes[1] != 0xD8) return 0;
  for (std::size_t end = size; end >= 4; --end) {
    if (bytes[end - 2] == 0xFF && bytes[end - 1] == 0xD9) return end;
  }
  return 0;
}

}  // namespace

FrameConverter::FrameConverter(V4l2PixelFormat format, int width_px, int height_px,
                               int bytes_per_line)
    : format_(format),
      width_px_(width_px),
      height_px_(height_px),
      bytes_per_line_(bytes_per_line) {}

Conversion FrameConverter::convert(const std::uint8_t* bytes, std::size_t bytes_used,
                                   bool want_grey) {
  try {
    switch (format_) {
      case V4l2PixelFormat::grey:
        return from_grey(bytes, bytes_used);
      case V4l2PixelFormat::yuyv:
        return from_yuyv(bytes, bytes_used, want_grey);
      case V4l2PixelFormat::mjpeg:
        return from_jpeg(bytes, bytes_used, want_grey);
    }
  } catch (const cv::Exception& error) {
    // OpenCV refusing a frame costs that frame, not the camera.
    return dropped(ConversionStatus::corrupt, std::string("conversion failed: ") + error.what());
  }
  return dropped(ConversionStatus::corrupt, "unknown pixel format");
}

std::optional<Conversion> FrameConverter::check_size(std::size_t bytes_used) const {
  const std::size_t needed = static_cast<std::size_t>(bytes_per_line_) * height_px_;
  if (bytes_used >= needed) return std::nullopt;
  return dropped(ConversionStatus::short_buffer, "short buffer: " + std::to_string(bytes_used) +
                                                     " bytes of the " + std::to_string(needed) +
                                                     " a frame needs");
}

Conversion FrameConverter::from_grey(const std::uint8_t* bytes, std::size_t bytes_used) const {
  if (auto short_buffer = check_size(bytes_used)) return *short_buffer;
  // Straight from the mmap buffer: no copy at all.
  Conversion conversion;
  conversion.data = bytes;
  conversion.stride_bytes = bytes_per_line_;
  conversion.format = hal::PixelFormat::grey8;
  return conversion;
}

Conversion FrameConverter::from_yuyv(const std::uint8_t* bytes, std::size_t bytes_used,
                                     bool want_grey) {
  if (auto short_buffer = check_size(bytes_used)) return *short_buffer;
  // Y0 U Y1 V: as two-channel pixels, channel 0 is the luma plane.
  const cv::Mat packed(height_px_, width_px_, CV_8UC2, const_cast<std::uint8_t*>(bytes),
                       static_cast<std::size_t>(bytes_per_line_));
  if (want_grey) {
    cv::extractChannel(packed, grey_, 0);
    return view_of(grey_, true);
  }
  cv::cvtColor(packed, bgr_, cv::COLOR_YUV2BGR_YUYV);
  return view_of(bgr_, true);
}

Conversion FrameConverter::from_jpeg(const std::uint8_t* bytes, std::size_t bytes_used,
                                     bool want_grey) {
  const std::size_t length = jpeg_length(bytes, bytes_used);
  if (length == 0) {
    return dropped(ConversionStatus::corrupt, "corrupt JPEG: no start or end marker in " +
                                                  std::to_string(bytes_used) +
                                                  " bytes (truncated?)");
  }
  cv::Mat& decoded = want_grey ? grey_ : bgr_;
  const cv::Mat encoded(1, static_cast<int>(length), CV_8UC1, const_cast<std::uint8_t*>(bytes));
  try {
    cv::imdecode(encoded, want_grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR, &decoded);
  } catch (const cv::Exception& error) {
    return dropped(ConversionStatus::corrupt, std::string("corrupt JPEG: ") + error.what());
  }
  if (decoded.empty()) {
    return dropped(ConversionStatus::corrupt, "corrupt JPEG: it does not decode");
  }
  if (decoded.cols != width_px_ || decoded.rows != height_px_) {
    return dropped(ConversionStatus::corrupt, "JPEG of " + std::to_string(decoded.cols) + "x" +
                                                  std::to_string(decoded.rows) + " in a " +
                                                  std::to_string(width_px_) + "x" +
                                                  std::to_string(height_px_) + " stream");
  }
  return view_of(decoded, true);
}

}  // namespace firetrack::drivers::v4l2_detail
