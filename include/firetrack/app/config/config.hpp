#pragma once
// firetrack's configuration: what the controller believes about its robot,
// camera, compensation and jet. Loaded from TOML (docs/configuration.md
// lists every key; config/firetrack.toml is the example) and validated
// completely before anything uses it.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firetrack/app/bms/bms_config.hpp"
#include "firetrack/app/config/devices_config.hpp"
#include "firetrack/app/config/vision_config.hpp"
#include "firetrack/app/daemon/daemon_config.hpp"
#include "firetrack/app/liveview/liveview_config.hpp"
#include "firetrack/app/records/records_config.hpp"
#include "firetrack/config/config_keys.hpp"
#include "firetrack/control/control_config.hpp"
#include "firetrack/geometry/aim_solver.hpp"
#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/geometry/camera_model.hpp"
#include "firetrack/geometry/compensation.hpp"
#include "firetrack/geometry/kinematics.hpp"
#include "firetrack/geometry/localisation.hpp"

namespace firetrack::app {

struct FiretrackConfig {
  std::string source;  // the file it came from, for messages
  geometry::RobotGeometry robot;
  geometry::AimLimits limits;
  geometry::CameraIntrinsics camera;
  std::vector<double> compensation_breakpoints_deg =
      geometry::ElevationCompensation::default_breakpoints_deg();
  std::vector<double> compensation_slopes;
  geometry::JetParameters jet;
  VisionConfig vision;             // optional [vision] section
  control::ControlConfig control;  // optional [control] section, with the vision parameters
  // The [devices] section: what the daemon drives. Absent in configs used
  // only by the simulator and the tools.
  std::optional<DevicesConfig> devices;
  DaemonConfig daemon;             // optional [daemon] section
  records::RecordsConfig records;  // optional [records] section
  bms::BmsServerConfig bms;        // optional [bms] section
  // optional [liveview] section
  liveview::LiveViewConfig liveview;
};

// Both throw config::ConfigError listing every problem, each with file,
// line and key.
FiretrackConfig load_config(const std::filesystem::path& path);
FiretrackConfig parse_config(std::string_view toml_text, std::string source_name);

// The rules across keys and sections, each at its key from the document's
// root ("control.scan.azimuth_max_deg"): the geometry's, the vision's, the
// control layer's (control::validate_keys), the devices', and those that
// span sections (test-shot aims within the joints' limits, the V4L2 camera
// delivering the calibrated image size).
std::vector<config::KeyProblem> validate(const FiretrackConfig& config);

// Every table of the configuration file with its keys: type, range,
// default, unit and doc, and the doc file that lists them. What the
// reader reads; docs/configuration.md is its Markdown form
// (firetrack-calibrate config-keys prints it).
std::vector<config::SectionInfo> config_sections();

}  // namespace firetrack::app
