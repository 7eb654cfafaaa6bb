#include <gtest/gtest.h>

#include <cstdlib>

#include "camera_test_support.hpp"
#include "fake_filter_switch.hpp"
#include "fake_v4l2_device.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera.hpp"
#include "test_card.hpp"

namespace firetrack::drivers::testing {
namespace {

struct Bgr {
  int b;
  int g;
  int r;
};

Bgr bgr_at(const hal::Frame& frame, int x, int y) {
  const std::uint8_t* pixel = frame.data + y * frame.stride_bytes + x * 3;
  return {pixel[0], pixel[1], pixel[2]};
}

int grey_at(const hal::Frame& frame, int x, int y) {
  return frame.data[y * frame.stride_bytes + x];
}

// Checks the card's colour half in the middle of each patch, away from the
// edges where JPEG's chroma blurs.
void expect_red_and_blue(const hal::Frame& frame) {
  const Bgr red = bgr_at(frame, kWidthPx / 4, kHeightPx * 3 / 4);
  EXPECT_GT(red.r, 200);
  EXPECT_LT(red.g, 50);
  EXPECT_LT(red.b, 50);
  const Bgr blue = bgr_at(frame, kWidthPx * 3 / 4, kHeightPx * 3 / 4);
  EXPECT_GT(blue.b, 200);
  EXPECT_LT(blue.g, 50);
  EXPECT_LT(blue.r, 50);
}

class V4l2ConversionTest : public ::testing::Test {
 protected:
  void TearDown() override { expect_protocol_kept(device_); }

  FakeV4l2Device device_;
};

TEST_F(V4l2ConversionTest, YuyvThroughTheIrFilterIsItsLumaPlane) {
  FakeFilterSwitch filter(hal::FilterPosition::ir_in);
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::yuyv), filter, clock, device_);
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.format, hal::PixelFormat::grey8);
  EXPECT_GE(frame.stride_bytes, kWidthPx);
  int wrong = 0;
  for (int y = 0; y < kHeightPx; ++y) {
    for (int x = 0; x < kWidthPx; ++x) {
      if (grey_at(frame, x, y) != card_yuv(x, y, kWidthPx, kHeightPx, device_.last_sequence()).y) {
        ++wrong;
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}

TEST_F(V4l2ConversionTest, YuyvWithoutTheFilterIsBgr) {
  FakeFilterSwitch filter(hal::FilterPosition::visible);
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::yuyv), filter, clock, device_);
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.format, hal::PixelFormat::bgr8);
  EXPECT_GE(frame.stride_bytes, kWidthPx * 3);
  EXPECT_EQ(frame.filter, hal::FilterPosition::visible);
  // The ramp has neutral chroma: grey, brighter to the right.
  const Bgr left = bgr_at(frame, 4, 4);
  const Bgr right = bgr_at(frame, 40, 4);
  EXPECT_LE(std::abs(left.b - left.r), 2);
  EXPECT_LE(std::abs(left.g - left.r), 2);
  EXPECT_GT(right.g, left.g + 30);
  expect_red_and_blue(frame);
}

TEST_F(V4l2ConversionTest, WhileTheFilterMovesTheRequestedPositionDecides) {
  FakeFilterSwitch filter(hal::FilterPosition::ir_in);
  filter.request(hal::FilterPosition::visible);
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::yuyv), filter, clock, device_);
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.format, hal::PixelFormat::bgr8);
  EXPECT_EQ(frame.filter, hal::FilterPosition::moving);
  filter.arrive();
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.filter, hal::FilterPosition::visible);
}

TEST_F(V4l2ConversionTest, GreyStaysGreyWithoutTheFilter) {
  FakeFilterSwitch filter(hal::FilterPosition::visible);
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::grey), filter, clock, device_);
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.format, hal::PixelFormat::grey8);
}

TEST_F(V4l2ConversionTest, MjpegThroughTheIrFilterDecodesToGrey) {
  FakeFilterSwitch filter(hal::FilterPosition::ir_in);
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::mjpeg), filter, clock, device_);
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.format, hal::PixelFormat::grey8);
  EXPECT_EQ(frame.width_px, kWidthPx);
  EXPECT_EQ(frame.height_px, kHeightPx);
  int worst = 0;
  for (int y = 0; y < kHeightPx / 2 - 8; ++y) {
    for (int x = 0; x < kWidthPx; ++x) {
      const int expected = card_yuv(x, y, kWidthPx, kHeightPx, device_.last_sequence()).y;
      worst = std::max(worst, std::abs(grey_at(frame, x, y) - expected));
    }
  }
  EXPECT_LE(worst, 8);  // JPEG at quality 95
  EXPECT_EQ(device_.queued_count(), 4U);
}

TEST_F(V4l2ConversionTest, MjpegWithoutTheFilterDecodesToBgr) {
  FakeFilterSwitch filter(hal::FilterPosition::visible);
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::mjpeg), filter, clock, device_);
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.format, hal::PixelFormat::bgr8);
  expect_red_and_blue(frame);
}

TEST_F(V4l2ConversionTest, CorruptJpegsAreDroppedAndCounted) {
  FakeFilterSwitch filter(hal::FilterPosition::visible);
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::mjpeg), filter, clock, device_);
  device_.push_frame(FakeFrame::with_jpeg(FakeJpeg::garbage));
  device_.push_frame(FakeFrame::with_jpeg(FakeJpeg::truncated));
  device_.push_frame(FakeFrame::with_jpeg(FakeJpeg::wrong_size));
  device_.push_frame(FakeFrame::with_bytes_used(0));
  device_.push_frame({});
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.sequence, 4U);
  EXPECT_EQ(camera.stats().frames_corrupt, 4U);
  EXPECT_EQ(camera.stats().failures, 0U);
  expect_red_and_blue(frame);
}

TEST_F(V4l2ConversionTest, PaddingAfterTheJpegIsIgnored) {
  FakeFilterSwitch filter(hal::FilterPosition::visible);
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::mjpeg), filter, clock, device_);
  ASSERT_TRUE(camera.is_open()) << camera.error();
  // Some cameras report the whole buffer as used; the fake fills it with 0xEE.
  device_.push_frame(FakeFrame::with_bytes_used(camera.stream_info()->image_size_bytes));
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(camera.stats().frames_corrupt, 0U);
  expect_red_and_blue(frame);
}

}  // namespace
}  // namespace firetrack::drivers::testing
