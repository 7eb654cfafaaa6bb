#include <gtest/gtest.h>

#include <chrono>

#include "camera_test_support.hpp"
#include "fake_filter_switch.hpp"
#include "fake_v4l2_device.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera.hpp"

namespace firetrack::drivers::testing {
namespace {

using ::testing::HasSubstr;

class V4l2UnplugTest : public ::testing::Test {
 protected:
  void TearDown() override { expect_protocol_kept(device_); }

  FakeV4l2Device device_;
  FakeFilterSwitch filter_{hal::FilterPosition::ir_in};
  ManualClock clock_;
  hal::Frame frame_;
};

TEST_F(V4l2UnplugTest, UnplugMidStreamFailsUntilReopenAfterReplug) {
  V4l2Camera camera(fake_config(V4l2PixelFormat::grey), filter_, clock_, device_);
  ASSERT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::frame) << camera.error();
  const std::uint64_t before_unplug = frame_.sequence;

  device_.push(FakeEvent::unplug_at_dqbuf);
  ASSERT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::failed);
  const std::string error = camera.error();
  EXPECT_THAT(error, HasSubstr("camera /dev/fake-video0"));
  EXPECT_THAT(error, HasSubstr("ENODEV"));
  EXPECT_FALSE(camera.is_open());
  // Everything let go: the file, the mappings, the stream.
  EXPECT_EQ(device_.open_fd_count(), 0);
  EXPECT_EQ(device_.mapping_count(), 0U);

  // Until reopened, every wait fails with the same reason, after the
  // caller's timeout: a loop paced by the camera must not spin meanwhile.
  const auto waited_from = std::chrono::steady_clock::now();
  EXPECT_EQ(camera.wait_for_frame(std::chrono::milliseconds(20), frame_),
            hal::CameraResult::failed);
  EXPECT_GE(std::chrono::steady_clock::now() - waited_from, std::chrono::milliseconds(20));
  EXPECT_EQ(camera.error(), error);

  // Still unplugged: reopening fails, saying so.
  EXPECT_FALSE(camera.reopen());
  EXPECT_THAT(camera.error(), HasSubstr("ENOENT"));

  device_.replug();
  ASSERT_TRUE(camera.reopen()) << camera.error();
  EXPECT_TRUE(camera.is_open());
  ASSERT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::frame) << camera.error();
  // One stream for the control code: the numbers go on.
  EXPECT_GT(frame_.sequence, before_unplug);
  EXPECT_EQ(device_.open_fd_count(), 1);
  EXPECT_EQ(device_.mapping_count(), 4U);
  EXPECT_EQ(camera.stats().opens, 2U);
  EXPECT_EQ(camera.stats().failures, 2U);
}

TEST_F(V4l2UnplugTest, HangUpAtPollNamesTheEventsAndErrno) {
  V4l2Camera camera(fake_config(), filter_, clock_, device_);
  ASSERT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::frame) << camera.error();
  device_.push(FakeEvent::unplug_at_poll);
  ASSERT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::failed);
  EXPECT_THAT(camera.error(), HasSubstr("camera /dev/fake-video0"));
  EXPECT_THAT(camera.error(), HasSubstr("POLLHUP"));
  EXPECT_THAT(camera.error(), HasSubstr("ENODEV"));
  EXPECT_FALSE(camera.is_open());
  device_.replug();
  ASSERT_TRUE(camera.reopen()) << camera.error();
  EXPECT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::frame) << camera.error();
}

TEST_F(V4l2UnplugTest, ReopenOfAHealthyCameraStartsAFreshStream) {
  V4l2Camera camera(fake_config(V4l2PixelFormat::grey), filter_, clock_, device_);
  ASSERT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::frame) << camera.error();
  ASSERT_TRUE(camera.reopen()) << camera.error();
  EXPECT_EQ(device_.successful_opens(), 2);
  EXPECT_EQ(device_.open_fd_count(), 1);
  EXPECT_EQ(device_.mapping_count(), 4U);
  EXPECT_EQ(device_.queued_count(), 4U);  // the held buffer went with the old stream
  EXPECT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::frame) << camera.error();
}

TEST_F(V4l2UnplugTest, DestructionReleasesTheDevice) {
  {
    V4l2Camera camera(fake_config(V4l2PixelFormat::grey), filter_, clock_, device_);
    ASSERT_EQ(camera.wait_for_frame(kWait, frame_), hal::CameraResult::frame) << camera.error();
  }
  EXPECT_EQ(device_.open_fd_count(), 0);
  EXPECT_EQ(device_.mapping_count(), 0U);
  EXPECT_FALSE(device_.streaming());
  EXPECT_EQ(device_.buffer_count(), 0U);
}

}  // namespace
}  // namespace firetrack::drivers::testing
