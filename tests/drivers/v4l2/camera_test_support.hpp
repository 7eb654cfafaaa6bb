#pragma once
// What the camera tests share: a config for the fake device, a check that
// the camera spoke the V4L2 protocol correctly, and the clock the tests set
// (the fake device never makes the camera wait, so the camera's clock only
// moves where a test moves it).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>

#include "fake_v4l2_device.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"
#include "firetrack/hal/clock.hpp"
#include "test_clocks.hpp"

namespace firetrack::drivers::testing {

using testing_support::ManualClock;

// Generous: the fake never makes the camera wait, so this only bounds a
// broken test.
constexpr hal::Duration kWait = std::chrono::seconds(5);
constexpr int kWidthPx = 64;
constexpr int kHeightPx = 48;

inline V4l2CameraConfig fake_config(V4l2PixelFormat format = V4l2PixelFormat::yuyv) {
  V4l2CameraConfig config;
  config.device = FakeDeviceOptions{}.path;
  config.pixel_format = format;
  config.width_px = kWidthPx;
  config.height_px = kHeightPx;
  config.fps = 30.0;
  config.buffer_count = 4;
  return config;
}

inline void expect_protocol_kept(const FakeV4l2Device& device) {
  for (const std::string& error : device.protocol_errors())
    ADD_FAILURE() << "V4L2 misuse: " << error;
}

}  // namespace firetrack::drivers::testing
