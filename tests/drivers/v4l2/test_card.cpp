#include "test_card.hpp"

namespace firetrack::drivers::testing {

YuvPixel card_yuv(int x, int y, int width, int height, std::uint32_t sequence) {
  if (y < height / 2) {
    const auto ramp =
        static_cast<std::uint8_t>(30 + (static_cast<std::uint32_t>(x + y) + sequence) % 200);
    return {ramp, 128, 128};
  }
  return x < width / 2 ? kCardRed : kCardBlue;
}

cv::Mat card_bgr(int width, int height, std::uint32_t sequence) {
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      cv::Vec3b& pixel = image.at<cv::Vec3b>(y, x);
      if (y < height / 2) {
        const std::uint8_t grey = card_yuv(x, y, width, height, sequence).y;
        pixel = {grey, grey, grey};
      } else {
        pixel = x < width / 2 ? cv::Vec3b{0, 0, 255} : cv::Vec3b{255, 0, 0};
      }
    }
  }
  return image;
}

}  // namespace firetrack::drivers::testing
