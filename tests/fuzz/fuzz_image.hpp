#pragma once
// A camera frame from a fuzz input, for the detector targets: size, grey or
// BGR and a row padding from a header, pixels from the bytes that follow
// (zero past the input's end). The frame is a view with the padding as its
// stride, as the controller wraps a driver's buffer, and its last pixel
// touches an inaccessible page.
//
// Header: byte 0, bit 0 BGR, bits 1 to 4 the padding in bytes; width and
// height (2 bytes each, 1 to kMaxFrameWidthPx, 1 to kMaxFrameHeightPx).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <span>

#include "fuzz_input.hpp"
#include "guarded_bytes.hpp"

namespace firetrack::fuzz {

// Small enough for thousands of detections a second, large enough for a
// flame and a jet of a few pixels' width.
inline constexpr int kMaxFrameWidthPx = 320;
inline constexpr int kMaxFrameHeightPx = 240;
inline constexpr int kMaxRowPaddingBytes = 15;
inline constexpr std::size_t kMaxFrameBytes =
    static_cast<std::size_t>(kMaxFrameWidthPx * 3 + kMaxRowPaddingBytes) * kMaxFrameHeightPx;

inline cv::Mat fuzz_frame(FuzzInput& input, GuardedBytes& memory) {
  const std::uint8_t layout = input.byte();
  const int channels = (layout & 1) != 0 ? 3 : 1;
  const int padding = (layout >> 1) & kMaxRowPaddingBytes;
  const int width_px = input.in_range(1, kMaxFrameWidthPx);
  const int height_px = input.in_range(1, kMaxFrameHeightPx);
  const auto row_bytes = static_cast<std::size_t>(width_px) * channels;
  const std::size_t stride = row_bytes + padding;
  const std::size_t total = stride * (height_px - 1) + row_bytes;
  std::uint8_t* pixels = memory.last(total);
  for (int row = 0; row < height_px; ++row) {
    std::uint8_t* at = pixels + stride * row;
    const std::span<const std::uint8_t> given = input.take(row_bytes);
    if (!given.empty()) std::memcpy(at, given.data(), given.size());
    std::fill(at + given.size(), at + row_bytes, std::uint8_t{0});
  }
  return cv::Mat(height_px, width_px, channels == 3 ? CV_8UC3 : CV_8UC1, pixels, stride);
}

}  // namespace firetrack::fuzz
