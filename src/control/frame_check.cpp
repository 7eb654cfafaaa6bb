#include "firetrack/control/frame_check.hpp"

#include <sstream>

namespace firetrack::control {
namespace {

int bytes_per_pixel(hal::PixelFormat format) { return format == hal::PixelFormat::grey8 ? 1 : 3; }

}  // namespace

FrameCheck::FrameCheck(int width_px, int height_px, const vision::FrameQualityLimits& ir_limits,
                       const vision::FrameQualityLimits& visible_limits)
    : width_px_(width_px),
      height_px_(height_px),
      ir_limits_(ir_limits),
      visible_limits_(visible_limits) {}

FrameCheckResult FrameCheck::check(const hal::Frame& frame) {
  if (!frame.data) return {FrameFault::header, "no pixel data"};
  if (frame.format != hal::PixelFormat::grey8 && frame.format != hal::PixelFormat::bgr8) {
    return {FrameFault::header, "unknown pixel format"};
  }
  if (frame.width_px != width_px_ || frame.height_px != height_px_) {
    std::ostringstream text;
    text << frame.width_px << "x" << frame.height_px << " px, but the camera is calibrated for "
         << width_px_ << "x" << height_px_;
    return {FrameFault::header, text.str()};
  }
  const long long row_bytes =
      static_cast<long long>(frame.width_px) * bytes_per_pixel(frame.format);
  if (frame.stride_bytes < row_bytes) {
    std::ostringstream text;
    text << "a stride of " << frame.stride_bytes << " bytes, shorter than a row of " << row_bytes;
    return {FrameFault::header, text.str()};
  }
  if (torn(frame)) {
    return {FrameFault::content, std::string(describe(vision::FrameVerdict::corrupted))};
  }
  return {};
}

bool FrameCheck::torn(const hal::Frame& frame) {
  // A reduced grey copy is enough: a torn transfer's filler rows stay
  // constant in it, real rows keep their sensor noise.
  const int rows = frame.height_px / 2;
  const int columns = frame.width_px / 2;
  reduced_.create(rows, columns, CV_8UC1);
  const int step = 2 * bytes_per_pixel(frame.format);
  for (int row = 0; row < rows; ++row) {
    const std::uint8_t* pixel =
        frame.data + static_cast<std::ptrdiff_t>(2 * row) * frame.stride_bytes;
    std::uint8_t* grey = reduced_.ptr<std::uint8_t>(row);
    if (frame.format == hal::PixelFormat::grey8) {
      for (int column = 0; column < columns; ++column, pixel += step) grey[column] = pixel[0];
    } else {
      for (int column = 0; column < columns; ++column, pixel += step) {
        grey[column] = static_cast<std::uint8_t>((pixel[0] + 2 * pixel[1] + pixel[2]) / 4);
      }
    }
  }
  vision::compute_grey_statistics(reduced_, statistics_);
  const vision::FrameQualityLimits& limits =
      frame.filter == hal::FilterPosition::ir_in ? ir_limits_ : visible_limits_;
  return vision::judge_frame(statistics_, limits) == vision::FrameVerdict::corrupted;
}

}  // namespace firetrack::control
