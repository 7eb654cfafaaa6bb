// The frame converter by itself, on what the v4l2_frames fuzz target found
// (tests/fuzz/regressions/v4l2_frames): geometries the camera never
// negotiates (the configuration and V4l2Session refuse them), where it now
// drops every frame with the reason instead of reading past the buffer,
// and an MJPEG frame whose damaged header claims a huge size.

#include "frame_converter.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace firetrack::drivers::v4l2_detail {
namespace {

using testing::HasSubstr;

TEST(FrameConverter, YuyvOfAnOddWidthIsDroppedNotReadPastTheRow) {
  // 1x1 YUYV: two bytes, where OpenCV would read a whole pair of four.
  FrameConverter converter(V4l2PixelFormat::yuyv, 1, 1, 2);
  const std::vector<std::uint8_t> bytes = {0x00, 0x80};
  for (const bool want_grey : {false, true}) {
    const Conversion conversion = converter.convert(bytes.data(), bytes.size(), want_grey);
    EXPECT_EQ(conversion.status, ConversionStatus::corrupt);
    EXPECT_THAT(conversion.problem, HasSubstr("odd width"));
    EXPECT_EQ(conversion.data, nullptr);
  }
}

TEST(FrameConverter, StrideBelowTheRowIsDropped) {
  const std::vector<std::uint8_t> bytes(64 * 4, 0x40);
  FrameConverter grey(V4l2PixelFormat::grey, 16, 4, 8);
  EXPECT_EQ(grey.convert(bytes.data(), bytes.size(), true).status, ConversionStatus::corrupt);
  EXPECT_THAT(grey.convert(bytes.data(), bytes.size(), true).problem,
              HasSubstr("8 bytes per line, fewer than the 16"));
  // 0 would be OpenCV's "rows packed", which the size check does not cover.
  FrameConverter yuyv(V4l2PixelFormat::yuyv, 16, 4, 0);
  EXPECT_EQ(yuyv.convert(bytes.data(), bytes.size(), false).status, ConversionStatus::corrupt);
}

// A 16x8 JPEG whose frame header (SOF0) claims `width` x `height`.
std::vector<std::uint8_t> jpeg_claiming(int width, int height) {
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", cv::Mat(8, 16, CV_8UC3, cv::Scalar(30, 120, 200)), jpeg);
  const std::uint8_t sof0[] = {0xFF, 0xC0};
  auto at = std::search(jpeg.begin(), jpeg.end(), std::begin(sof0), std::end(sof0));
  EXPECT_NE(at, jpeg.end());
  if (at == jpeg.end()) return jpeg;
  at += 5;  // marker, length, precision
  at[0] = static_cast<std::uint8_t>(height >> 8);
  at[1] = static_cast<std::uint8_t>(height);
  at[2] = static_cast<std::uint8_t>(width >> 8);
  at[3] = static_cast<std::uint8_t>(width);
  return jpeg;
}

TEST(FrameConverter, JpegClaimingAHugeSizeIsDroppedBeforeDecoding) {
  // The fuzzer's frame claimed 64288x10768: decoding it took 2.6 to 5.5 s
  // and 2.7 GB here. Refused from its header, it takes no time at all.
  const std::vector<std::uint8_t> jpeg = jpeg_claiming(64288, 10768);
  FrameConverter converter(V4l2PixelFormat::mjpeg, 16, 8, 0);
  for (const bool want_grey : {false, true}) {
    const auto start = std::chrono::steady_clock::now();
    const Conversion conversion = converter.convert(jpeg.data(), jpeg.size(), want_grey);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
    EXPECT_EQ(conversion.status, ConversionStatus::corrupt);
    EXPECT_THAT(conversion.problem, HasSubstr("JPEG of 64288x10768 in a 16x8 stream"));
  }
  const std::vector<std::uint8_t> right = jpeg_claiming(16, 8);
  EXPECT_EQ(converter.convert(right.data(), right.size(), false).status, ConversionStatus::ok);
}

TEST(FrameConverter, EvenYuyvWithItsStrideStillConverts) {
  const std::vector<std::uint8_t> bytes(2 * 36, 0x80);
  FrameConverter converter(V4l2PixelFormat::yuyv, 2, 2, 36);
  const Conversion conversion = converter.convert(bytes.data(), bytes.size(), true);
  ASSERT_EQ(conversion.status, ConversionStatus::ok) << conversion.problem;
  EXPECT_EQ(conversion.data[0], 0x80);
}

}  // namespace
}  // namespace firetrack::drivers::v4l2_detail
