#include "frame_converter.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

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

// The width and height the JPEG's frame header (SOFn) declares, read before
// decoding: libjpeg allocates and decodes whatever size a damaged header
// claims (up to a gigapixel in OpenCV), seconds of work and gigabytes on the
// camera's thread for one frame. nullopt where the markers before the first
// scan hold no frame header or run past `length`.
std::optional<cv::Size> jpeg_frame_size(const std::uint8_t* bytes, std::size_t length) {
  std::size_t at = 2;  // past SOI
  while (at + 4 <= length) {
    if (bytes[at] != 0xFF) return std::nullopt;
    const std::uint8_t marker = bytes[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) {  // no length follows
      at += 2;
      continue;
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // a scan or the end first
    const std::size_t segment = static_cast<std::size_t>(bytes[at + 2]) << 8 | bytes[at + 3];
    const bool frame_header =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame_header) {
      // Length, precision, height, width.
      if (segment < 7 || at + 9 > length) return std::nullopt;
      return cv::Size(bytes[at + 7] << 8 | bytes[at + 8], bytes[at + 5] << 8 | bytes[at + 6]);
    }
    if (segment < 2) return std::nullopt;
    at += 2 + segment;
  }
  return std::nullopt;
}

std::string size_text(int width_px, int height_px) {
  return std::to_string(width_px) + "x" + std::to_string(height_px);
}

// Why frames of this geometry cannot be converted without reading past the
// buffer, or nothing. V4l2Session and the configuration refuse such formats
// already; the converter checks again because it is the code that reads
// the device's memory. OpenCV reads YUYV in whole pixel pairs, so an odd
// width reads past every row's end; a stride below the row's bytes hands
// out rows that overlap or run past the buffer.
std::string geometry_problem(V4l2PixelFormat format, int width_px, int height_px,
                             int bytes_per_line) {
  const std::string size = size_text(width_px, height_px);
  if (width_px <= 0 || height_px <= 0) return "a frame size of " + size;
  if (format == V4l2PixelFormat::mjpeg) return {};
  if (format == V4l2PixelFormat::yuyv && width_px % 2 != 0) {
    return "an odd width in " + size + " YUYV, which packs pixels in pairs";
  }
  const long long row_bytes =
      static_cast<long long>(width_px) * (format == V4l2PixelFormat::yuyv ? 2 : 1);
  if (bytes_per_line < row_bytes) {
    return std::to_string(bytes_per_line) + " bytes per line, fewer than the " +
           std::to_string(row_bytes) + " a " + size + " row needs";
  }
  return {};
}

}  // namespace

FrameConverter::FrameConverter(V4l2PixelFormat format, int width_px, int height_px,
                               int bytes_per_line)
    : format_(format),
      width_px_(width_px),
      height_px_(height_px),
      bytes_per_line_(bytes_per_line),
      geometry_problem_(geometry_problem(format, width_px, height_px, bytes_per_line)) {}

Conversion FrameConverter::convert(const std::uint8_t* bytes, std::size_t bytes_used,
                                   bool want_grey) {
  if (!geometry_problem_.empty()) {
    return dropped(ConversionStatus::corrupt, "unusable format: " + geometry_problem_);
  }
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
  const std::optional<cv::Size> declared = jpeg_frame_size(bytes, length);
  if (!declared) {
    return dropped(ConversionStatus::corrupt, "corrupt JPEG: no frame header before its data");
  }
  if (declared->width != width_px_ || declared->height != height_px_) {
    return dropped(ConversionStatus::corrupt,
                   "JPEG of " + size_text(declared->width, declared->height) + " in a " +
                       size_text(width_px_, height_px_) + " stream");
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
    return dropped(ConversionStatus::corrupt, "JPEG of " + size_text(decoded.cols, decoded.rows) +
                                                  " in a " + size_text(width_px_, height_px_) +
                                                  " stream");
  }
  return view_of(decoded, true);
}

}  // namespace firetrack::drivers::v4l2_detail
