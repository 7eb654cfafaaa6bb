#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <algorithm>
#include <string>

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/v4l2/v4l2_camera_section.hpp"

namespace firetrack::drivers {
namespace {

using config::ConfigIssue;
using config::TomlDocument;

struct ReadResult {
  V4l2CameraConfig config;
  std::vector<ConfigIssue> issues;
};

ReadResult read(const std::string& text) {
  TomlDocument document = TomlDocument::parse(text, "test.toml");
  ReadResult result;
  auto root = document.root();
  if (auto table = root.required_table("camera")) result.config = read_v4l2_camera_section(*table);
  result.issues = document.issues();
  return result;
}

// The issue for `key`, which must name the file and line.
const ConfigIssue* issue_at(const ReadResult& result, const std::string& key) {
  const auto found = std::find_if(result.issues.begin(), result.issues.end(),
                                  [&key](const ConfigIssue& issue) { return issue.key == key; });
  return found == result.issues.end() ? nullptr : &*found;
}

std::string all_issues(const ReadResult& result) {
  std::string text;
  for (const ConfigIssue& issue : result.issues) text += issue.to_string() + "\n";
  return text;
}

TEST(V4l2CameraConfigTest, ReadsEveryKey) {
  const ReadResult result = read(R"(
[camera]
device = "/dev/v4l/by-id/usb-Cam-video-index0"
pixel_format = "mjpeg"
width_px = 1920
height_px = 1080
fps = 7.5
buffer_count = 6

[camera.ir_controls]
gain = 12
exposure_absolute_100us = 40
exposure_auto = 1

[[camera.ir_controls.raw]]
id = 0x009a0910
value = -3

[camera.visible_controls]
exposure_auto = 3
auto_white_balance = 0
white_balance_temperature_k = 5600
)");
  ASSERT_TRUE(result.issues.empty()) << all_issues(result);
  const V4l2CameraConfig& config = result.config;
  EXPECT_EQ(config.device, "/dev/v4l/by-id/usb-Cam-video-index0");
  EXPECT_EQ(config.pixel_format, V4l2PixelFormat::mjpeg);
  EXPECT_EQ(config.width_px, 1920);
  EXPECT_EQ(config.height_px, 1080);
  EXPECT_DOUBLE_EQ(config.fps, 7.5);
  EXPECT_EQ(config.buffer_count, 6);
  // Automatic modes first whatever the order in the file, raw ones last.
  ASSERT_EQ(config.ir_controls.size(), 4U);
  EXPECT_EQ(config.ir_controls[0].id, static_cast<std::uint32_t>(V4L2_CID_EXPOSURE_AUTO));
  EXPECT_EQ(config.ir_controls[0].value, 1);
  EXPECT_EQ(config.ir_controls[1].id, static_cast<std::uint32_t>(V4L2_CID_EXPOSURE_ABSOLUTE));
  EXPECT_EQ(config.ir_controls[1].value, 40);
  EXPECT_EQ(config.ir_controls[2].id, static_cast<std::uint32_t>(V4L2_CID_GAIN));
  EXPECT_EQ(config.ir_controls[2].value, 12);
  EXPECT_EQ(config.ir_controls[3].id, 0x009a0910U);
  EXPECT_EQ(config.ir_controls[3].value, -3);
  EXPECT_EQ(config.ir_controls[3].name, "raw 0x009a0910");
  ASSERT_EQ(config.visible_controls.size(), 3U);
  EXPECT_EQ(config.visible_controls[1].id, static_cast<std::uint32_t>(V4L2_CID_AUTO_WHITE_BALANCE));
  EXPECT_EQ(config.visible_controls[2].id,
            static_cast<std::uint32_t>(V4L2_CID_WHITE_BALANCE_TEMPERATURE));
  EXPECT_EQ(config.visible_controls[2].value, 5600);
}

TEST(V4l2CameraConfigTest, EmptyTableGivesDefaults) {
  const ReadResult result = read("[camera]\n");
  ASSERT_TRUE(result.issues.empty()) << all_issues(result);
  EXPECT_EQ(result.config.device, "/dev/video0");
  EXPECT_EQ(result.config.pixel_format, V4l2PixelFormat::yuyv);
  EXPECT_EQ(result.config.width_px, 1280);
  EXPECT_EQ(result.config.height_px, 720);
  EXPECT_DOUBLE_EQ(result.config.fps, 30.0);
  EXPECT_EQ(result.config.buffer_count, 4);
  EXPECT_TRUE(result.config.ir_controls.empty());
  EXPECT_TRUE(result.config.visible_controls.empty());
  EXPECT_TRUE(validate(result.config).empty());
}

TEST(V4l2CameraConfigTest, BadValuesNameTheirKeyAndLine) {
  const ReadResult result = read(R"([camera]
pixel_format = "rgb24"
width_px = "wide"
buffer_count = 2
fps = 0
colour = true
)");
  const ConfigIssue* format = issue_at(result, "camera.pixel_format");
  ASSERT_NE(format, nullptr) << all_issues(result);
  EXPECT_EQ(format->file, "test.toml");
  EXPECT_EQ(format->line, 2);
  EXPECT_NE(format->message.find("\"mjpeg\""), std::string::npos) << format->message;
  const ConfigIssue* width = issue_at(result, "camera.width_px");
  ASSERT_NE(width, nullptr) << all_issues(result);
  EXPECT_EQ(width->line, 3);
  EXPECT_NE(width->message.find("whole number"), std::string::npos) << width->message;
  const ConfigIssue* buffers = issue_at(result, "camera.buffer_count");
  ASSERT_NE(buffers, nullptr) << all_issues(result);
  EXPECT_EQ(buffers->line, 4);
  EXPECT_NE(buffers->message.find("at least 4"), std::string::npos) << buffers->message;
  const ConfigIssue* fps = issue_at(result, "camera.fps");
  ASSERT_NE(fps, nullptr) << all_issues(result);
  EXPECT_EQ(fps->line, 5);
  const ConfigIssue* unknown = issue_at(result, "camera.colour");
  ASSERT_NE(unknown, nullptr) << all_issues(result);
  EXPECT_EQ(unknown->line, 6);
  EXPECT_EQ(unknown->message, "unknown key");
}

TEST(V4l2CameraConfigTest, BadControlsNameTheirKeyAndLine) {
  const ReadResult result = read(R"([camera]
[camera.ir_controls]
exposure = 40
exposure_auto = 7
[[camera.ir_controls.raw]]
id = 0
value = 1
[camera.visible_controls]
gain = "high"
)");
  const ConfigIssue* unknown = issue_at(result, "camera.ir_controls.exposure");
  ASSERT_NE(unknown, nullptr) << all_issues(result);
  EXPECT_EQ(unknown->line, 3);
  const ConfigIssue* mode = issue_at(result, "camera.ir_controls.exposure_auto");
  ASSERT_NE(mode, nullptr) << all_issues(result);
  EXPECT_EQ(mode->line, 4);
  EXPECT_NE(mode->message.find("at most 3"), std::string::npos) << mode->message;
  const ConfigIssue* raw_id = issue_at(result, "camera.ir_controls.raw[0].id");
  ASSERT_NE(raw_id, nullptr) << all_issues(result);
  EXPECT_EQ(raw_id->line, 6);
  const ConfigIssue* gain = issue_at(result, "camera.visible_controls.gain");
  ASSERT_NE(gain, nullptr) << all_issues(result);
  EXPECT_EQ(gain->line, 9);
}

TEST(V4l2CameraConfigTest, CrossKeyRulesAreReportedAtTheirKeys) {
  const ReadResult result = read(R"([camera]
width_px = 641
[camera.ir_controls]
exposure_absolute_100us = 40
[camera.visible_controls]
white_balance_temperature_k = 5000
auto_white_balance = 1
gain = 3
[[camera.visible_controls.raw]]
id = 0x00980913
value = 4
)");
  EXPECT_EQ(result.issues.size(), 4U) << all_issues(result);
  const auto expect_at = [&result](const std::string& key, int line, const std::string& text) {
    const ConfigIssue* issue = issue_at(result, key);
    ASSERT_NE(issue, nullptr) << key << "\n" << all_issues(result);
    EXPECT_EQ(issue->line, line) << issue->to_string();
    EXPECT_NE(issue->message.find(text), std::string::npos) << issue->to_string();
  };
  expect_at("camera.width_px", 2, "must be even for YUYV");
  expect_at("camera.ir_controls.exposure_absolute_100us", 4, "manual exposure");
  expect_at("camera.visible_controls.white_balance_temperature_k", 6, "automatic white balance");
  // 0x00980913 is V4L2_CID_GAIN: set by name and number, only one may win.
  expect_at("camera.visible_controls.raw 0x00980913", 5, "the same control is set twice");
}

TEST(V4l2CameraConfigTest, ValidateChecksConfigsBuiltInCode) {
  V4l2CameraConfig config;
  EXPECT_TRUE(validate(config).empty());
  config.buffer_count = 3;
  config.device.clear();
  config.fps = 0.0;
  const std::vector<std::string> problems = validate(config);
  // The keys' ranges first (the reader's own), then the rules.
  ASSERT_EQ(problems.size(), 3U);
  EXPECT_EQ(problems[0].rfind("fps:", 0), 0U) << problems[0];
  EXPECT_EQ(problems[1].rfind("buffer_count:", 0), 0U) << problems[1];
  EXPECT_EQ(problems[2].rfind("device:", 0), 0U) << problems[2];
}

}  // namespace
}  // namespace firetrack::drivers
