#include <gtest/gtest.h>

#include <chrono>

#include "camera_test_support.hpp"
#include "fake_filter_switch.hpp"
#include "fake_v4l2_device.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera.hpp"
#include "test_card.hpp"

namespace firetrack::drivers::testing {
namespace {

using ::testing::HasSubstr;

class V4l2CaptureTest : public ::testing::Test {
 protected:
  void TearDown() override { expect_protocol_kept(device_); }

  FakeV4l2Device device_;
  FakeFilterSwitch filter_{hal::FilterPosition::ir_in};
  ManualClock clock_;
};

TEST_F(V4l2CaptureTest, GreyFramesComeStraightFromTheMmapBuffer) {
  V4l2Camera camera(fake_config(V4l2PixelFormat::grey), filter_, clock_, device_);
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.format, hal::PixelFormat::grey8);
  EXPECT_EQ(frame.width_px, kWidthPx);
  EXPECT_EQ(frame.height_px, kHeightPx);
  // The device's stride, padding and all: no copy was made.
  EXPECT_EQ(frame.stride_bytes, static_cast<int>(device_.bytes_per_line()));
  EXPECT_EQ(frame.stride_bytes, kWidthPx + 8);
  int wrong = 0;
  for (int y = 0; y < kHeightPx; ++y) {
    for (int x = 0; x < kWidthPx; ++x) {
      const std::uint8_t expected = card_yuv(x, y, kWidthPx, kHeightPx, device_.last_sequence()).y;
      if (frame.data[y * frame.stride_bytes + x] != expected) ++wrong;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(frame.filter, hal::FilterPosition::ir_in);
}

TEST_F(V4l2CaptureTest, ZeroCopyBufferGoesBackOnlyWhenTheNextFrameIsAsked) {
  V4l2Camera camera(fake_config(V4l2PixelFormat::grey), filter_, clock_, device_);
  hal::Frame first;
  ASSERT_EQ(camera.wait_for_frame(kWait, first), hal::CameraResult::frame) << camera.error();
  const std::uint32_t first_sequence = device_.last_sequence();
  // The camera holds one buffer while the frame is in use.
  EXPECT_EQ(device_.queued_count(), 3U);
  const std::uint8_t first_pixel = first.data[0];
  EXPECT_EQ(first_pixel, card_yuv(0, 0, kWidthPx, kHeightPx, first_sequence).y);
  hal::Frame second;
  ASSERT_EQ(camera.wait_for_frame(kWait, second), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(device_.queued_count(), 3U);  // the first went back, the second is held
  EXPECT_NE(second.data, first.data);
  EXPECT_EQ(second.sequence, first.sequence + 1);
}

TEST_F(V4l2CaptureTest, ConvertedFramesGiveTheBufferBackAtOnce) {
  V4l2Camera camera(fake_config(V4l2PixelFormat::yuyv), filter_, clock_, device_);
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(device_.queued_count(), 4U);
}

TEST_F(V4l2CaptureTest, FramesCarryTheKernelsMonotonicTimestamp) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  hal::Frame frame;
  for (int index = 0; index < 3; ++index) {
    ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
    EXPECT_EQ(frame.captured.time_since_epoch().count(), device_.last_timestamp_ns());
    EXPECT_EQ(frame.sequence, static_cast<std::uint64_t>(index));
  }
}

TEST_F(V4l2CaptureTest, WithoutAMonotonicTimestampFramesAreStampedWhenDequeued) {
  device_.options().timestamp_flags = V4L2_BUF_FLAG_TIMESTAMP_COPY;
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  hal::Frame frame;
  clock_.advance_s(1234.5);
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.captured, ManualClock::at_s(1234.5));  // the camera's clock, not the kernel's
  clock_.advance(std::chrono::milliseconds(40));
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.captured, ManualClock::at_s(1234.5) + std::chrono::milliseconds(40));
}

TEST_F(V4l2CaptureTest, SequenceGapsAreCountedAsDroppedFrames) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  device_.push_frame({});
  device_.push_frame(FakeFrame::after_lost(2));  // two frames lost in between
  device_.push_frame({});
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame);
  EXPECT_EQ(frame.sequence, 0U);
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame);
  EXPECT_EQ(frame.sequence, 3U);
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame);
  EXPECT_EQ(frame.sequence, 4U);
  EXPECT_EQ(camera.stats().frames_dropped, 2U);
  EXPECT_EQ(camera.stats().frames_delivered, 3U);
}

TEST_F(V4l2CaptureTest, ErrorFlaggedFramesAreRequeuedAndCounted) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  device_.push_frame(FakeFrame::flagged());
  device_.push_frame(FakeFrame::flagged());
  device_.push_frame({});
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.sequence, 2U);  // the flagged ones are a gap to the control code
  const V4l2CameraStats stats = camera.stats();
  EXPECT_EQ(stats.frames_error_flagged, 2U);
  EXPECT_EQ(stats.frames_dropped, 0U);
  EXPECT_EQ(stats.frames_delivered, 1U);
  EXPECT_EQ(device_.queued_count(), 4U);
}

TEST_F(V4l2CaptureTest, ShortBuffersAreDroppedAndCounted) {
  V4l2Camera camera(fake_config(V4l2PixelFormat::grey), filter_, clock_, device_);
  device_.push_frame(FakeFrame::with_bytes_used(100));
  device_.push_frame({});
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.sequence, 1U);
  EXPECT_EQ(camera.stats().frames_short, 1U);
  EXPECT_EQ(device_.queued_count(), 3U);  // the short one went back, the good one is held
}

TEST_F(V4l2CaptureTest, BytesUsedBeyondTheBufferIsCorrupt) {
  V4l2Camera camera(fake_config(V4l2PixelFormat::yuyv), filter_, clock_, device_);
  device_.push_frame(FakeFrame::with_bytes_used(1U << 30));
  device_.push_frame({});
  hal::Frame frame;
  ASSERT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(camera.stats().frames_corrupt, 1U);
}

TEST_F(V4l2CaptureTest, PollTimeoutIsATimeoutAndTheStreamGoesOn) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  device_.push(FakeEvent::poll_timeout);
  hal::Frame frame;
  EXPECT_EQ(camera.wait_for_frame(std::chrono::milliseconds(50), frame),
            hal::CameraResult::timeout);
  EXPECT_EQ(camera.stats().timeouts, 1U);
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
}

TEST_F(V4l2CaptureTest, InterruptedPollIsRetried) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  device_.push(FakeEvent::poll_interrupted);
  device_.push(FakeEvent::poll_interrupted);
  device_.push(FakeEvent::poll_interrupted);
  hal::Frame frame;
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(camera.stats().failures, 0U);
  EXPECT_EQ(camera.stats().timeouts, 0U);
}

TEST_F(V4l2CaptureTest, IoErrorFailsOneWaitAndTheStreamGoesOn) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  device_.push(FakeEvent::dqbuf_io_error);
  hal::Frame frame;
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::failed);
  EXPECT_THAT(camera.error(), HasSubstr("camera /dev/fake-video0"));
  EXPECT_THAT(camera.error(), HasSubstr("VIDIOC_DQBUF failed"));
  EXPECT_THAT(camera.error(), HasSubstr("EIO"));
  EXPECT_TRUE(camera.is_open());
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(camera.stats().failures, 1U);
}

TEST_F(V4l2CaptureTest, DroppedFramesDoNotStretchTheWait) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  device_.push_frame(FakeFrame::flagged());
  device_.push_frame({});
  hal::Frame frame;
  // A zero timeout looks once: the flagged frame uses it up.
  EXPECT_EQ(camera.wait_for_frame(hal::Duration::zero(), frame), hal::CameraResult::timeout);
  EXPECT_EQ(camera.stats().frames_error_flagged, 1U);
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(frame.sequence, 1U);
}

TEST_F(V4l2CaptureTest, StatisticsAddUp) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  device_.push_frame({});
  device_.push(FakeEvent::poll_timeout);
  device_.push_frame(FakeFrame::flagged());
  device_.push_frame(FakeFrame::after_lost(1));
  hal::Frame frame;
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame);
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::timeout);
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame);
  const V4l2CameraStats stats = camera.stats();
  EXPECT_EQ(stats.frames_delivered, 2U);
  EXPECT_EQ(stats.frames_error_flagged, 1U);
  EXPECT_EQ(stats.frames_dropped, 1U);
  EXPECT_EQ(stats.timeouts, 1U);
  EXPECT_EQ(stats.failures, 0U);
  EXPECT_EQ(frame.sequence, 3U);
}

}  // namespace
}  // namespace firetrack::drivers::testing
