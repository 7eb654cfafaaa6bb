#pragma once
// The picture the fake camera shows, known pixel by pixel so that the tests
// can check each conversion: the top half a luma ramp on neutral chroma
// (shifted by the frame's sequence number, to tell frames apart), the bottom
// half red on the left and blue on the right.

#include <cstdint>
#include <opencv2/core.hpp>

namespace firetrack::drivers::testing {

struct YuvPixel {
  std::uint8_t y;
  std::uint8_t u;  // Cb
  std::uint8_t v;  // Cr
};

// BT.601 limited-range values of pure red and pure blue.
constexpr YuvPixel kCardRed{81, 90, 240};
constexpr YuvPixel kCardBlue{41, 240, 110};

YuvPixel card_yuv(int x, int y, int width, int height, std::uint32_t sequence);

// The same card in BGR, as the fake's MJPEG encodes it.
cv::Mat card_bgr(int width, int height, std::uint32_t sequence);

}  // namespace firetrack::drivers::testing
