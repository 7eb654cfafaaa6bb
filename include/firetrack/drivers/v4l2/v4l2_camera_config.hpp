#pragma once
// Settings of the V4L2 camera: which device, which format and rate, and the
// exposure/gain/white-balance controls applied for each filter position.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firetrack/config/config_keys.hpp"

namespace firetrack::drivers {

enum class V4l2PixelFormat { yuyv, mjpeg, grey };

std::string_view to_string(V4l2PixelFormat format);

// One control write (VIDIOC_S_CTRL). `name` is the config key it came from,
// for log messages.
struct V4l2ControlSetting {
  std::uint32_t id = 0;
  std::string name;
  std::int32_t value = 0;
};

// Applied in order: the named controls come first in the order the device
// needs them (auto modes before the manual values they unlock), then the raw
// ones as written.
using V4l2ControlProfile = std::vector<V4l2ControlSetting>;

struct V4l2CameraConfig {
  // A device node or a stable udev symlink (/dev/v4l/by-id/...).
  std::string device = "/dev/video0";
  V4l2PixelFormat pixel_format = V4l2PixelFormat::yuyv;
  int width_px = 1280;
  int height_px = 720;
  double fps = 30.0;
  int buffer_count = 4;
  V4l2ControlProfile ir_controls;       // applied when the IR filter is requested in
  V4l2ControlProfile visible_controls;  // applied when the filter is requested out
};

// The control names the config accepts, each with its V4L2 control id, in
// the order they are applied.
struct V4l2NamedControl {
  std::string_view key;
  std::uint32_t id;
  std::int32_t min_value;
  std::int32_t max_value;
};
const std::vector<V4l2NamedControl>& v4l2_named_controls();

// The camera table's keys and its two control profiles' (ir_controls,
// visible_controls, each with [[raw]] controls by number), each with its
// range and doc; the defaults are the initialisers above.
const config::Tables<V4l2CameraConfig>& v4l2_camera_tables();

// The keys of one [[raw]] table of a profile: a control by its number.
const config::Keys<V4l2ControlSetting>& v4l2_raw_control_keys();

// Every problem: values outside their keys' ranges (for a struct built in
// code), then the rules across keys. Empty when the config is consistent.
std::vector<config::KeyProblem> validate_keys(const V4l2CameraConfig& config);
// The same as "key: message" lines.
std::vector<std::string> validate(const V4l2CameraConfig& config);

}  // namespace firetrack::drivers
