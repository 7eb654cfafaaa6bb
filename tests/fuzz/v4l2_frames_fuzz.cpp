// The V4L2 frame conversion on arbitrary buffers: GREY, YUYV and MJPEG
// bytes under any claimed size, converted as the camera converts a
// dequeued buffer (to grey for the IR filter, then to colour, reusing the
// converter's buffers). The bytes end at an inaccessible page, so that
// OpenCV or libjpeg reading past bytes_used faults. A conversion that
// succeeds must describe pixels the caller can read in full.
//
// The claims are free: sizes tiny, odd and huge, strides above and below
// the row's bytes. V4l2Session and the configuration refuse most of them
// before the converter sees them, but the converter must not rely on it.
//
// Input: byte 0, the format (modulo 3: GREY, YUYV, MJPEG); byte 1, bit 0
// grey first; width and height (2 bytes each, 1 to 16384); the stride's
// difference from the row's bytes (1 byte, signed; MJPEG has none); then
// the buffer's bytes.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "frame_converter.hpp"
#include "fuzz_input.hpp"
#include "guarded_bytes.hpp"

namespace {

using firetrack::drivers::V4l2PixelFormat;
using firetrack::drivers::v4l2_detail::Conversion;
using firetrack::drivers::v4l2_detail::ConversionStatus;
using firetrack::drivers::v4l2_detail::FrameConverter;

constexpr int kMaxSidePx = 16384;  // the configuration's limit

volatile std::uint32_t sink = 0;

// Reads every pixel the conversion hands out, as the vision would.
void read_all(const Conversion& conversion, int width_px, int height_px) {
  const int channels = conversion.format == firetrack::hal::PixelFormat::bgr8 ? 3 : 1;
  const std::size_t row_bytes = static_cast<std::size_t>(width_px) * channels;
  if (conversion.data == nullptr || conversion.stride_bytes < 0 ||
      static_cast<std::size_t>(conversion.stride_bytes) < row_bytes) {
    std::abort();
  }
  std::uint32_t sum = 0;
  for (int row = 0; row < height_px; ++row) {
    const std::uint8_t* pixels =
        conversion.data + static_cast<std::size_t>(row) * conversion.stride_bytes;
    for (std::size_t at = 0; at < row_bytes; ++at) sum += pixels[at];
  }
  sink = sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static firetrack::fuzz::GuardedBytes buffer(1 << 22);
  firetrack::fuzz::FuzzInput input(data, size);
  const std::uint8_t format_byte = input.byte();
  const bool grey_first = (input.byte() & 1) != 0;
  const int width_px = input.in_range(1, kMaxSidePx);
  const int height_px = input.in_range(1, kMaxSidePx);
  const int padding = static_cast<std::int8_t>(input.byte());
  const std::span<const std::uint8_t> bytes = input.rest();
  if (bytes.size() > buffer.capacity()) return 0;

  const V4l2PixelFormat formats[] = {V4l2PixelFormat::grey, V4l2PixelFormat::yuyv,
                                     V4l2PixelFormat::mjpeg};
  const V4l2PixelFormat format = formats[format_byte % 3];
  const int bytes_per_line = format == V4l2PixelFormat::mjpeg
                                 ? 0
                                 : width_px * (format == V4l2PixelFormat::yuyv ? 2 : 1) + padding;

  std::uint8_t* delivered = buffer.last(bytes.size());
  if (!bytes.empty()) std::memcpy(delivered, bytes.data(), bytes.size());
  FrameConverter converter(format, width_px, height_px, bytes_per_line);
  for (const bool want_grey : {grey_first, !grey_first}) {
    const Conversion conversion = converter.convert(delivered, bytes.size(), want_grey);
    if (conversion.status == ConversionStatus::ok) {
      read_all(conversion, width_px, height_px);
    } else if (conversion.problem.empty()) {
      std::abort();  // a dropped frame is always logged with its reason
    }
  }
  return 0;
}
