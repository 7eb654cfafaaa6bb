#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <utility>
#include <vector>

#include "camera_test_support.hpp"
#include "fake_filter_switch.hpp"
#include "fake_v4l2_device.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera.hpp"

namespace firetrack::drivers::testing {
namespace {

using Writes = std::vector<std::pair<std::uint32_t, std::int32_t>>;

constexpr std::uint32_t kExposureAuto = V4L2_CID_EXPOSURE_AUTO;
constexpr std::uint32_t kExposure = V4L2_CID_EXPOSURE_ABSOLUTE;
constexpr std::uint32_t kGain = V4L2_CID_GAIN;
constexpr std::uint32_t kWhiteBalanceAuto = V4L2_CID_AUTO_WHITE_BALANCE;
constexpr std::uint32_t kVendorControl = 0x009a0910;

V4l2CameraConfig profiled_config() {
  V4l2CameraConfig config = fake_config();
  config.ir_controls = {{kExposureAuto, "exposure_auto", V4L2_EXPOSURE_MANUAL},
                        {kExposure, "exposure_absolute_100us", 20},
                        {kGain, "gain", 4}};
  config.visible_controls = {{kExposureAuto, "exposure_auto", V4L2_EXPOSURE_APERTURE_PRIORITY},
                             {kWhiteBalanceAuto, "auto_white_balance", 1},
                             {kVendorControl, "raw 0x009a0910", -2}};
  return config;
}

class V4l2ControlsTest : public ::testing::Test {
 protected:
  void TearDown() override { expect_protocol_kept(device_); }

  hal::CameraResult next_frame(V4l2Camera& camera) { return camera.wait_for_frame(kWait, frame_); }

  FakeV4l2Device device_;
  FakeFilterSwitch filter_{hal::FilterPosition::ir_in};
  ManualClock clock_;
  hal::Frame frame_;
};

TEST_F(V4l2ControlsTest, EachFilterSwitchAppliesItsProfileOnce) {
  V4l2Camera camera(profiled_config(), filter_, clock_, device_);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(device_.control_writes(), (Writes{{kExposureAuto, 1}, {kExposure, 20}, {kGain, 4}}));
  device_.clear_control_writes();
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame);
  EXPECT_TRUE(device_.control_writes().empty());  // nothing changed: nothing written

  filter_.request(hal::FilterPosition::visible);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame);
  EXPECT_EQ(device_.control_writes(),
            (Writes{{kExposureAuto, 3}, {kWhiteBalanceAuto, 1}, {kVendorControl, -2}}));
  EXPECT_EQ(frame_.filter, hal::FilterPosition::moving);
  device_.clear_control_writes();
  filter_.arrive();
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame);
  EXPECT_TRUE(device_.control_writes().empty());  // arriving is no new request
  EXPECT_EQ(frame_.filter, hal::FilterPosition::visible);

  filter_.request(hal::FilterPosition::ir_in);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame);
  EXPECT_EQ(device_.control_writes(), (Writes{{kExposureAuto, 1}, {kExposure, 20}, {kGain, 4}}));
  EXPECT_EQ(camera.stats().controls_refused, 0U);
}

TEST_F(V4l2ControlsTest, ARefusedControlIsCountedAndTheOthersStillApply) {
  device_.options().refused_controls = {kGain};
  V4l2Camera camera(profiled_config(), filter_, clock_, device_);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(device_.control_writes(), (Writes{{kExposureAuto, 1}, {kExposure, 20}}));
  EXPECT_EQ(camera.stats().controls_refused, 1U);
  filter_.request(hal::FilterPosition::visible);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame);
  filter_.request(hal::FilterPosition::ir_in);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame);
  EXPECT_EQ(camera.stats().controls_refused, 2U);  // refused again, counted again
  EXPECT_EQ(camera.stats().failures, 0U);
}

TEST_F(V4l2ControlsTest, NoProfileUntilAPositionIsRequested) {
  FakeFilterSwitch filter(hal::FilterPosition::unknown);
  ManualClock clock;
  V4l2Camera camera(profiled_config(), filter, clock, device_);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame) << camera.error();
  EXPECT_TRUE(device_.control_writes().empty());
  filter.request(hal::FilterPosition::visible);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame);
  EXPECT_EQ(device_.control_writes().size(), 3U);
}

TEST_F(V4l2ControlsTest, ReopenAppliesTheProfileAgain) {
  V4l2Camera camera(profiled_config(), filter_, clock_, device_);
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame) << camera.error();
  device_.clear_control_writes();
  ASSERT_TRUE(camera.reopen()) << camera.error();
  ASSERT_EQ(next_frame(camera), hal::CameraResult::frame) << camera.error();
  EXPECT_EQ(device_.control_writes(), (Writes{{kExposureAuto, 1}, {kExposure, 20}, {kGain, 4}}));
}

}  // namespace
}  // namespace firetrack::drivers::testing
