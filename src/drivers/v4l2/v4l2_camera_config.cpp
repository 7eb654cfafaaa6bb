#include "firetrack/drivers/v4l2/v4l2_camera_config.hpp"

#include <linux/videodev2.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>

namespace firetrack::drivers {

namespace {

using config::NumberRange;
using config::TableReader;

constexpr long long kMaxImageSidePx = 16384;
constexpr long long kMinBuffers = 4;
constexpr long long kMaxBuffers = 32;
constexpr double kMinFps = 0.5;
constexpr double kMaxFps = 1000.0;
constexpr std::int32_t kInt32Max = std::numeric_limits<std::int32_t>::max();
constexpr std::int32_t kInt32Min = std::numeric_limits<std::int32_t>::min();

std::string raw_name(std::uint32_t id) {
  char name[32];
  std::snprintf(name, sizeof name, "raw 0x%08x", id);
  return name;
}

const V4l2ControlSetting* find(const V4l2ControlProfile& profile, std::uint32_t id) {
  const auto found =
      std::find_if(profile.begin(), profile.end(),
                   [id](const V4l2ControlSetting& setting) { return setting.id == id; });
  return found == profile.end() ? nullptr : &*found;
}

V4l2ControlProfile read_profile(TableReader& parent, std::string_view key) {
  V4l2ControlProfile profile;
  std::optional<TableReader> table = parent.optional_table(key);
  if (!table) return profile;
  for (const V4l2NamedControl& named : v4l2_named_controls()) {
    if (!table->has(named.key)) continue;
    const long long value =
        table->integer_or(named.key, named.min_value, named.min_value, named.max_value);
    profile.push_back({named.id, std::string(named.key), static_cast<std::int32_t>(value)});
  }
  // Controls without a name here (a vendor's own, say) by their numeric id.
  for (TableReader& raw : table->table_array("raw")) {
    const long long id = raw.required_integer("id", 1, std::numeric_limits<std::uint32_t>::max());
    const long long value = raw.required_integer("value", kInt32Min, kInt32Max);
    raw.reject_unknown_keys();
    profile.push_back({static_cast<std::uint32_t>(id), raw_name(static_cast<std::uint32_t>(id)),
                       static_cast<std::int32_t>(value)});
  }
  table->reject_unknown_keys();
  return profile;
}

V4l2PixelFormat pixel_format_from(const std::string& name) {
  if (name == "mjpeg") return V4l2PixelFormat::mjpeg;
  if (name == "grey") return V4l2PixelFormat::grey;
  return V4l2PixelFormat::yuyv;
}

void validate_profile(const V4l2ControlProfile& profile, std::string_view table,
                      std::vector<std::string>& problems) {
  const std::string prefix = std::string(table) + ".";
  const V4l2ControlSetting* exposure_auto = find(profile, V4L2_CID_EXPOSURE_AUTO);
  if (find(profile, V4L2_CID_EXPOSURE_ABSOLUTE) != nullptr &&
      (exposure_auto == nullptr || exposure_auto->value != V4L2_EXPOSURE_MANUAL)) {
    problems.push_back(prefix +
                       "exposure_absolute_100us: cameras honour it only in manual exposure; set "
                       "exposure_auto = 1 in the same table");
  }
  const V4l2ControlSetting* white_balance_auto = find(profile, V4L2_CID_AUTO_WHITE_BALANCE);
  if (find(profile, V4L2_CID_WHITE_BALANCE_TEMPERATURE) != nullptr &&
      (white_balance_auto == nullptr || white_balance_auto->value != 0)) {
    problems.push_back(prefix +
                       "white_balance_temperature_k: cameras honour it only with automatic white "
                       "balance off; set auto_white_balance = 0 in the same table");
  }
  std::set<std::uint32_t> seen;
  for (const V4l2ControlSetting& setting : profile) {
    if (setting.id == 0) problems.push_back(prefix + setting.name + ": control id 0 is not valid");
    if (!seen.insert(setting.id).second) {
      problems.push_back(prefix + setting.name + ": the same control is set twice");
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

V4l2CameraConfig read_v4l2_camera_config(TableReader& table) {
  V4l2CameraConfig config;
  config.device = table.string_or("device", config.device);
  config.pixel_format = pixel_format_from(table.choice_or(
      "pixel_format", std::string(to_string(config.pixel_format)), {"yuyv", "mjpeg", "grey"}));
  config.width_px =
      static_cast<int>(table.integer_or("width_px", config.width_px, 16, kMaxImageSidePx));
  config.height_px =
      static_cast<int>(table.integer_or("height_px", config.height_px, 16, kMaxImageSidePx));
  config.fps = table.number_or("fps", config.fps, NumberRange::between(kMinFps, kMaxFps));
  config.buffer_count = static_cast<int>(
      table.integer_or("buffer_count", config.buffer_count, kMinBuffers, kMaxBuffers));
  config.ir_controls = read_profile(table, "ir_controls");
  config.visible_controls = read_profile(table, "visible_controls");
  for (std::string& problem : validate(config)) table.report("", std::move(problem));
  table.reject_unknown_keys();
  return config;
}

std::vector<std::string> validate(const V4l2CameraConfig& config) {
  std::vector<std::string> problems;
  if (config.device.empty()) problems.push_back("device: must name a device node or symlink");
  if (config.width_px <= 0 || config.height_px <= 0) {
    problems.push_back("width_px, height_px: must be positive");
  }
  if (config.pixel_format == V4l2PixelFormat::yuyv && config.width_px % 2 != 0) {
    problems.push_back("width_px: must be even for YUYV, which packs pixels in pairs");
  }
  if (!(config.fps >= kMinFps && config.fps <= kMaxFps)) {
    problems.push_back("fps: must be at least 0.5 and at most 1000");
  }
  if (config.buffer_count < kMinBuffers) {
    problems.push_back("buffer_count: must be at least 4 to stream without dropping frames");
  }
  validate_profile(config.ir_controls, "ir_controls", problems);
  validate_profile(config.visible_controls, "visible_controls", problems);
  return problems;
}

}  // namespace firetrack::drivers
