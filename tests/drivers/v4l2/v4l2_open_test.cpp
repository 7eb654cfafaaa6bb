#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "camera_test_support.hpp"
#include "fake_filter_switch.hpp"
#include "fake_v4l2_device.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera.hpp"

namespace firetrack::drivers::testing {
namespace {

using ::testing::HasSubstr;

// The device is released completely after a failed open.
void expect_released(const FakeV4l2Device& device) {
  EXPECT_EQ(device.open_fd_count(), 0);
  EXPECT_EQ(device.mapping_count(), 0U);
  EXPECT_FALSE(device.streaming());
  expect_protocol_kept(device);
}

TEST(V4l2OpenTest, NegotiatesFormatRateAndBuffers) {
  FakeV4l2Device device;
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  ASSERT_TRUE(camera.is_open()) << camera.error();
  const std::optional<V4l2StreamInfo> info = camera.stream_info();
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->fourcc, "YUYV");
  EXPECT_EQ(info->width_px, kWidthPx);
  EXPECT_EQ(info->height_px, kHeightPx);
  EXPECT_EQ(info->bytes_per_line, kWidthPx * 2 + 8);  // the fake pads each row
  EXPECT_DOUBLE_EQ(info->fps, 30.0);
  EXPECT_EQ(info->buffer_count, 4);
  EXPECT_EQ(info->card, "Fake Camera");
  EXPECT_EQ(info->driver, "fakecam");
  EXPECT_EQ(info->resolved_path, "/dev/fake-video0");
  EXPECT_TRUE(device.streaming());
  EXPECT_EQ(device.open_fd_count(), 1);
  EXPECT_EQ(device.mapping_count(), 4U);
  EXPECT_EQ(device.queued_count(), 4U);
  EXPECT_EQ(camera.stats().opens, 1U);
  expect_protocol_kept(device);
}

TEST(V4l2OpenTest, NodeCapabilitiesRuleWhereTheDeviceReportsThem) {
  // The physical device captures, but this node is its metadata node.
  FakeDeviceOptions options;
  options.capabilities =
      V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS;
  options.device_caps = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("camera /dev/fake-video0"));
  EXPECT_THAT(camera.error(), HasSubstr("no V4L2_CAP_VIDEO_CAPTURE"));
  expect_released(device);
}

TEST(V4l2OpenTest, WholeDeviceCapabilitiesCountWithoutDeviceCaps) {
  FakeDeviceOptions options;
  options.capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;  // no DEVICE_CAPS flag
  options.device_caps = 0;                                             // then meaningless
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  EXPECT_TRUE(camera.is_open()) << camera.error();
}

TEST(V4l2OpenTest, DeviceWithoutStreamingIsRefused) {
  FakeDeviceOptions options;
  options.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("/dev/fake-video0"));
  EXPECT_THAT(camera.error(), HasSubstr("no V4L2_CAP_STREAMING"));
  expect_released(device);
}

TEST(V4l2OpenTest, FormatTheDeviceDoesNotOfferIsNamedWithWhatItOffers) {
  FakeDeviceOptions options;
  options.formats = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_GREY};
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::mjpeg), filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("does not offer MJPG"));
  EXPECT_THAT(camera.error(), HasSubstr("it offers YUYV, GREY"));
  expect_released(device);
}

TEST(V4l2OpenTest, MjpegAcceptsACameraThatCallsItJpeg) {
  FakeDeviceOptions options;
  options.formats = {V4L2_PIX_FMT_JPEG};
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(V4l2PixelFormat::mjpeg), filter, clock, device);
  ASSERT_TRUE(camera.is_open()) << camera.error();
  EXPECT_EQ(camera.stream_info()->fourcc, "JPEG");
}

TEST(V4l2OpenTest, RefusedFormatIsAClearError) {
  FakeDeviceOptions options;
  options.refuse_format = true;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("VIDIOC_S_FMT 64x48 YUYV refused"));
  EXPECT_THAT(camera.error(), HasSubstr("EINVAL"));
  expect_released(device);
}

TEST(V4l2OpenTest, AlteredSizeIsAClearError) {
  FakeDeviceOptions options;
  options.forced_size = std::make_pair(32U, 24U);
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("set 32x24 YUYV instead of the configured 64x48 YUYV"));
  expect_released(device);
}

TEST(V4l2OpenTest, AlteredFormatIsAClearError) {
  FakeDeviceOptions options;
  options.forced_format = V4L2_PIX_FMT_GREY;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("set 64x48 GREY instead of the configured 64x48 YUYV"));
}

TEST(V4l2OpenTest, ReportsTheFrameRateTheDeviceSet) {
  FakeDeviceOptions options;
  options.forced_timeperframe = v4l2_fract{1, 15};
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  ASSERT_TRUE(camera.is_open()) << camera.error();
  EXPECT_DOUBLE_EQ(camera.stream_info()->fps, 15.0);
}

TEST(V4l2OpenTest, FractionalFrameRateIsAskedAsAFraction) {
  FakeV4l2Device device;
  FakeFilterSwitch filter;
  V4l2CameraConfig config = fake_config();
  config.fps = 7.5;
  ManualClock clock;
  V4l2Camera camera(config, filter, clock, device);
  ASSERT_TRUE(camera.is_open()) << camera.error();
  EXPECT_DOUBLE_EQ(camera.stream_info()->fps, 7.5);
}

TEST(V4l2OpenTest, FixedRateDeviceStillOpensAndReportsItsRate) {
  FakeDeviceOptions options;
  options.timeperframe_settable = false;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  V4l2CameraConfig config = fake_config();
  config.fps = 60.0;
  ManualClock clock;
  V4l2Camera camera(config, filter, clock, device);
  ASSERT_TRUE(camera.is_open()) << camera.error();
  EXPECT_DOUBLE_EQ(camera.stream_info()->fps, 30.0);  // the fake's own rate
}

TEST(V4l2OpenTest, FewerThanFourBuffersIsAClearError) {
  FakeDeviceOptions options;
  options.max_buffers = 3;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("granted only 3 of 4 mmap buffers"));
  EXPECT_EQ(device.buffer_count(), 0U);  // handed back with REQBUFS 0
  expect_released(device);
}

TEST(V4l2OpenTest, UsesEveryBufferAsked) {
  FakeV4l2Device device;
  FakeFilterSwitch filter;
  V4l2CameraConfig config = fake_config();
  config.buffer_count = 6;
  ManualClock clock;
  V4l2Camera camera(config, filter, clock, device);
  ASSERT_TRUE(camera.is_open()) << camera.error();
  EXPECT_EQ(camera.stream_info()->buffer_count, 6);
  EXPECT_EQ(device.mapping_count(), 6U);
}

TEST(V4l2OpenTest, MissingDeviceNamesPathAndErrno) {
  FakeV4l2Device device;
  FakeFilterSwitch filter;
  V4l2CameraConfig config = fake_config();
  config.device = "/dev/fake-video9";
  ManualClock clock;
  V4l2Camera camera(config, filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("cannot open camera /dev/fake-video9"));
  EXPECT_THAT(camera.error(), HasSubstr("ENOENT"));
  hal::Frame frame;
  EXPECT_EQ(camera.wait_for_frame(std::chrono::milliseconds(1), frame), hal::CameraResult::failed);
  EXPECT_THAT(camera.error(), HasSubstr("/dev/fake-video9"));
  EXPECT_EQ(camera.stats().failures, 1U);
}

TEST(V4l2OpenTest, PermissionProblemSaysWhatToDo) {
  FakeDeviceOptions options;
  options.open_error = EACCES;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  EXPECT_THAT(camera.error(), HasSubstr("EACCES"));
  EXPECT_THAT(camera.error(), HasSubstr("'video' group"));
}

TEST(V4l2OpenTest, MisconfiguredCameraIsNotOpened) {
  FakeV4l2Device device;
  FakeFilterSwitch filter;
  V4l2CameraConfig config = fake_config();
  config.buffer_count = 2;
  config.width_px = 63;
  ManualClock clock;
  V4l2Camera camera(config, filter, clock, device);
  EXPECT_FALSE(camera.is_open());
  EXPECT_THAT(camera.error(), HasSubstr("camera /dev/fake-video0 is misconfigured"));
  EXPECT_THAT(camera.error(), HasSubstr("buffer_count"));
  EXPECT_THAT(camera.error(), HasSubstr("width_px"));
  EXPECT_EQ(device.successful_opens(), 0);
  EXPECT_FALSE(camera.reopen());
}

TEST(V4l2OpenTest, ReopenSucceedsOnceTheProblemIsGone) {
  FakeDeviceOptions options;
  options.refuse_format = true;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  ManualClock clock;
  V4l2Camera camera(fake_config(), filter, clock, device);
  ASSERT_FALSE(camera.is_open());
  device.options().refuse_format = false;
  EXPECT_TRUE(camera.reopen()) << camera.error();
  hal::Frame frame;
  EXPECT_EQ(camera.wait_for_frame(kWait, frame), hal::CameraResult::frame);
  expect_protocol_kept(device);
}

// A udev symlink is resolved to its node, and errors name both.
class V4l2SymlinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("firetrack-v4l2-" + std::to_string(::getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(folder_ / "by-id");
    std::ofstream(folder_ / "video7").put('\0');
    std::filesystem::create_symlink("../video7",
                                    folder_ / "by-id" / "usb-Fake_Camera-video-index0");
    node_ = std::filesystem::canonical(folder_ / "video7").string();
    link_ = (folder_ / "by-id" / "usb-Fake_Camera-video-index0").string();
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::filesystem::path folder_;
  std::string node_;
  std::string link_;
};

TEST_F(V4l2SymlinkTest, OpensTheNodeTheLinkPointsTo) {
  FakeDeviceOptions options;
  options.path = node_;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  V4l2CameraConfig config = fake_config();
  config.device = link_;
  ManualClock clock;
  V4l2Camera camera(config, filter, clock, device);
  ASSERT_TRUE(camera.is_open()) << camera.error();
  EXPECT_EQ(camera.stream_info()->device, link_);
  EXPECT_EQ(camera.stream_info()->resolved_path, node_);
}

TEST_F(V4l2SymlinkTest, ErrorsNameTheLinkAndTheNode) {
  FakeDeviceOptions options;
  options.path = node_;
  options.refuse_format = true;
  FakeV4l2Device device(options);
  FakeFilterSwitch filter;
  V4l2CameraConfig config = fake_config();
  config.device = link_;
  ManualClock clock;
  V4l2Camera camera(config, filter, clock, device);
  EXPECT_THAT(camera.error(), HasSubstr("camera " + link_ + " (" + node_ + ")"));
}

}  // namespace
}  // namespace firetrack::drivers::testing
