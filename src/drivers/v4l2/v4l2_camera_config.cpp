#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"

#include <linux/videodev2.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>

namespace firetrack::drivers {

namespace {

using config::NumberRange;

constexpr long long kMaxImageSidePx = 16384;
constexpr long long kMinBuffers = 4;
constexpr long long kMaxBuffers = 32;
constexpr double kMinFps = 0.5;
constexpr double kMaxFps = 1000.0;
constexpr std::int32_t kInt32Max = std::numeric_limits<std::int32_t>::max();
constexpr std::int32_t kInt32Min = std::numeric_limits<std::int32_t>::min();

std::string hex(std::uint32_t id) {
  char text[16];
  std::snprintf(text, sizeof text, "%08x", id);
  return text;
}

const V4l2ControlSetting* find(const V4l2ControlProfile& profile, std::uint32_t id) {
  const auto found =
      std::find_if(profile.begin(), profile.end(),
                   [id](const V4l2ControlSetting& setting) { return setting.id == id; });
  return found == profile.end() ? nullptr : &*found;
}

void validate_profile(const V4l2ControlProfile& profile, std::string_view table,
                      std::vector<config::KeyProblem>& problems) {
  const std::string prefix = std::string(table) + ".";
  const V4l2ControlSetting* exposure_auto = find(profile, V4L2_CID_EXPOSURE_AUTO);
  if (find(profile, V4L2_CID_EXPOSURE_ABSOLUTE) != nullptr &&
      (exposure_auto == nullptr || exposure_auto->value != V4L2_EXPOSURE_MANUAL)) {
    problems.push_back({prefix + "exposure_absolute_100us",
                        "cameras honour it only in manual exposure; set exposure_auto = 1 in the "
                        "same table"});
  }
  const V4l2ControlSetting* white_balance_auto = find(profile, V4L2_CID_AUTO_WHITE_BALANCE);
  if (find(profile, V4L2_CID_WHITE_BALANCE_TEMPERATURE) != nullptr &&
      (white_balance_auto == nullptr || white_balance_auto->value != 0)) {
    problems.push_back({prefix + "white_balance_temperature_k",
                        "cameras honour it only with automatic white balance off; set "
                        "auto_white_balance = 0 in the same table"});
  }
  std::set<std::uint32_t> seen;
  for (const V4l2ControlSetting& setting : profile) {
    if (setting.id == 0) problems.push_back({prefix + setting.name, "control id 0 is not valid"});
    if (!seen.insert(setting.id).second) {
      problems.push_back({prefix + setting.name, "the same control is set twice"});
    }
  }
}

}  // namespace

std::string_view to_string(V4l2PixelFormat format) {
  switch (format) {
    case V4l2PixelFormat::yuyv:
      return "yuyv";
    case V4l2PixelFormat::mjpeg:
      return "mjpeg";
    case V4l2PixelFormat::grey:
      return "grey";
  }
  return "unknown";
}

const std::vector<V4l2NamedControl>& v4l2_named_controls() {
  // Automatic modes first: a camera takes a manual exposure or colour
  // temperature only once its automatic mode is off.
  static const std::vector<V4l2NamedControl> controls = {
      {"exposure_auto", V4L2_CID_EXPOSURE_AUTO, 0, 3},
      {"exposure_absolute_100us", V4L2_CID_EXPOSURE_ABSOLUTE, 1, kInt32Max},
      {"gain", V4L2_CID_GAIN, 0, kInt32Max},
      {"auto_white_balance", V4L2_CID_AUTO_WHITE_BALANCE, 0, 1},
      {"white_balance_temperature_k", V4L2_CID_WHITE_BALANCE_TEMPERATURE, 1000, 20000},
  };
  return controls;
}

namespace {

// The named controls of one profile, in the order they are applied.
config::Keys<V4l2ControlProfile> named_control_keys() {
  config::Keys<V4l2ControlProfile> keys;
  for (const V4l2NamedControl& named : v4l2_named_controls()) {
    const std::uint32_t id = named.id;
    const std::string key(named.key);
    keys.push_back(config::integer<V4l2ControlProfile>(
        key,
        [id](const V4l2ControlProfile& profile) -> std::optional<long long> {
          if (const V4l2ControlSetting* setting = find(profile, id)) return setting->value;
          return std::nullopt;
        },
        [id, key](V4l2ControlProfile& profile, long long value) {
          profile.push_back({id, key, static_cast<std::int32_t>(value)});
        },
        named.min_value, named.max_value, "",
        "V4L2 control 0x" + hex(named.id) + "; absent: left as it is"));
  }
  return keys;
}

}  // namespace

const config::Keys<V4l2ControlSetting>& v4l2_raw_control_keys() {
  static const config::Keys<V4l2ControlSetting> keys{
      config::integer("id", &V4l2ControlSetting::id, 1, std::numeric_limits<std::uint32_t>::max(),
                      "", "the control's V4L2 id")
          .required(),
      config::integer("value", &V4l2ControlSetting::value, kInt32Min, kInt32Max, "",
                      "the value written")
          .required(),
  };
  return keys;
}

const config::Tables<V4l2CameraConfig>& v4l2_camera_tables() {
  using Camera = V4l2CameraConfig;
  static const config::Tables<Camera> tables = [] {
    const std::string doc = "docs/hardware-v4l2.md";
    config::Tables<Camera> made{
        {"",
         doc,
         {
             config::text("device", &Camera::device,
                          "the device node, or better a /dev/v4l/by-id/... symlink"),
             config::choice("pixel_format", &Camera::pixel_format,
                            {{"yuyv", V4l2PixelFormat::yuyv},
                             {"mjpeg", V4l2PixelFormat::mjpeg},
                             {"grey", V4l2PixelFormat::grey}},
                            "the format the camera delivers"),
             config::integer("width_px", &Camera::width_px, 16, kMaxImageSidePx, "px",
                             "image width; must be [camera]'s"),
             config::integer("height_px", &Camera::height_px, 16, kMaxImageSidePx, "px",
                             "image height; must be [camera]'s"),
             config::number("fps", &Camera::fps, NumberRange::between(kMinFps, kMaxFps), "frames/s",
                            "the frame rate asked for"),
             config::integer("buffer_count", &Camera::buffer_count, kMinBuffers, kMaxBuffers, "",
                             "mmap buffers: at least 4 to stream without dropping frames"),
         }},
        config::table<Camera>("ir_controls", doc, named_control_keys(), &Camera::ir_controls),
        config::table<Camera>("visible_controls", doc, named_control_keys(),
                              &Camera::visible_controls),
    };
    return made;
  }();
  return tables;
}

std::vector<config::KeyProblem> validate_keys(const V4l2CameraConfig& config) {
  std::vector<config::KeyProblem> problems = config::check_tables(v4l2_camera_tables(), config);
  if (config.device.empty()) problems.push_back({"device", "must name a device node or symlink"});
  if (config.pixel_format == V4l2PixelFormat::yuyv && config.width_px % 2 != 0) {
    problems.push_back({"width_px", "must be even for YUYV, which packs pixels in pairs"});
  }
  validate_profile(config.ir_controls, "ir_controls", problems);
  validate_profile(config.visible_controls, "visible_controls", problems);
  return problems;
}

std::vector<std::string> validate(const V4l2CameraConfig& config) {
  return config::as_lines(validate_keys(config));
}

}  // namespace firetrack::drivers
