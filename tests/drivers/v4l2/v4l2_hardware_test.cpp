// Against a real camera: /dev/video0, or the node $FIRETRACK_V4L2_DEVICE
// names, with the format in $FIRETRACK_V4L2_PIXEL_FORMAT (yuyv, mjpeg or
// grey; yuyv by default) at 640x480. Skipped where there is no such node.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "fake_filter_switch.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera.hpp"
#include "firetrack/hal/monotonic_clock.hpp"

namespace firetrack::drivers {
namespace {

std::string environment_or(const char* name, const char* fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : fallback;
}

TEST(V4l2HardwareTest, StreamsFramesFromARealCamera) {
  const std::string device = environment_or("FIRETRACK_V4L2_DEVICE", "/dev/video0");
  if (!std::filesystem::exists(device)) {
    GTEST_SKIP() << "no camera at " << device << " (set FIRETRACK_V4L2_DEVICE to test one)";
  }
  V4l2CameraConfig config;
  config.device = device;
  const std::string format = environment_or("FIRETRACK_V4L2_PIXEL_FORMAT", "yuyv");
  config.pixel_format = format == "mjpeg"  ? V4l2PixelFormat::mjpeg
                        : format == "grey" ? V4l2PixelFormat::grey
                                           : V4l2PixelFormat::yuyv;
  config.width_px = 640;
  config.height_px = 480;
  testing::FakeFilterSwitch filter(hal::FilterPosition::visible);
  const hal::MonotonicClock clock;
  V4l2Camera camera(config, filter, clock);
  ASSERT_TRUE(camera.is_open()) << camera.error();

  hal::Frame frame;
  hal::Timestamp previous{};
  for (int index = 0; index < 10; ++index) {
    ASSERT_EQ(camera.wait_for_frame(std::chrono::seconds(5), frame), hal::CameraResult::frame)
        << camera.error();
    EXPECT_EQ(frame.width_px, 640);
    EXPECT_EQ(frame.height_px, 480);
    ASSERT_NE(frame.data, nullptr);
    // On the same clock as the control code, and going forward.
    const auto age = std::chrono::steady_clock::now() - frame.captured;
    EXPECT_LT(age, std::chrono::seconds(5));
    EXPECT_GT(frame.captured, previous);
    previous = frame.captured;
  }
  EXPECT_EQ(camera.stats().frames_delivered, 10U);
  ASSERT_TRUE(camera.reopen()) << camera.error();
  EXPECT_EQ(camera.wait_for_frame(std::chrono::seconds(5), frame), hal::CameraResult::frame)
      << camera.error();
}

}  // namespace
}  // namespace firetrack::drivers
