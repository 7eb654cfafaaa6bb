#include "firetrack/drivers/v4l2/v4l2_camera_section.hpp"

#include <cstdio>

#include "firetrack/config/read_keys.hpp"

namespace firetrack::drivers {

namespace {

std::string raw_name(std::uint32_t id) {
  char name[32];
  std::snprintf(name, sizeof name, "raw 0x%08x", id);
  return name;
}

// Controls without a name here (a vendor's own, say) by their numeric id,
// after the named ones.
void read_raw_controls(config::OpenedTables& opened, const std::string& profile_key,
                       V4l2ControlProfile& profile) {
  config::TableReader* table = opened.find(profile_key);
  if (table == nullptr) return;
  for (config::TableReader& raw : table->table_array("raw")) {
    V4l2ControlSetting setting;
    config::read_section(raw, config::Tables<V4l2ControlSetting>{{"", "", v4l2_raw_control_keys()}},
                         setting);
    setting.name = raw_name(setting.id);
    profile.push_back(setting);
  }
}

}  // namespace

V4l2CameraConfig read_v4l2_camera_section(config::TableReader& table) {
  V4l2CameraConfig config;
  config::OpenedTables opened(table);
  config::read_tables(opened, v4l2_camera_tables(), config);
  read_raw_controls(opened, "ir_controls", config.ir_controls);
  read_raw_controls(opened, "visible_controls", config.visible_controls);
  opened.reject_unknown_keys();
  table.reject_unknown_keys();
  config::report_problems(table, validate_keys(config));
  return config;
}

}  // namespace firetrack::drivers
