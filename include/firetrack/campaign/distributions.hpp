#pragma once
// What firetrack-campaign draws each trial's world from: one uniform
// distribution [low, high] per parameter (low = high fixes it), read from a
// TOML file by config::Key descriptors (errors as file:line: key: message,
// unknown keys refused). The defaults are the member initialisers below;
// config/campaign.toml spells them out and docs/simulator.md lists every
// key (distributions_sections() is its table).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "firetrack/config/config_keys.hpp"
#include "firetrack/geometry/ballistics.hpp"

namespace firetrack::campaign {

// A uniform distribution over [low, high].
struct Uniform {
  double low = 0.0;
  double high = 0.0;
  double at(double unit_share) const { return low + unit_share * (high - low); }
};

// Each trial's incident: how long, and when the alarm comes.
struct TrialSettings {
  double duration_s = 180.0;
  double alarm_at_s = 1.0;
  // The flow of the monitor, for the litres of water off target: the world
  // has no flow rate of its own yet.
  double flow_l_per_s = 25.0;
};

struct FireDistributions {
  // The fire's position is uniform over the monitoring area (the
  // configuration's monitoring radius, scan sector and nearest scan range)
  // where it is within this share of the world's own jet's reach.
  double reach_share = 0.95;
  Uniform diameter_m{0.3, 3.0};
};

struct WindDistributions {
  Uniform speed_mps{0.0, 8.0};
  Uniform direction_deg{0.0, 360.0};  // where it blows to, from the x axis
  // The gusts follow the mean wind (docs/simulator.md, "The gusts and
  // their sources"): each component's standard deviation is the turbulence
  // intensity times the mean speed, and at least the calm air's.
  Uniform turbulence_intensity{0.1, 0.4};
  Uniform calm_gust_mps{0.3, 0.6};
  Uniform gust_period_s{2.0, 10.0};  // their time scale
};

// The real jet against the configuration's [jet] model.
struct JetDistributions {
  Uniform drag_factor{0.5, 2.5};  // the world jet's drag_scale
  Uniform velocity_coefficient{0.85, 0.99};
  Uniform pressure_factor{0.7, 1.3};   // times the model's pressure_mpa
  Uniform misalignment_deg{0.0, 1.0};  // the jet leaving off the nozzle's axis
  Uniform misalignment_direction_deg{0.0, 360.0};
  Uniform valve_stroke_s{1.0, 3.0};
};

// What commissioning leaves: each joint's zero, the camera's mounting.
struct InstallationDistributions {
  Uniform joint_zero_error_deg{-0.3, 0.3};  // each joint
  Uniform mount_error_deg{-0.3, 0.3};       // each of roll, pitch and yaw
  Uniform backlash_deg{0.0, 0.2};           // each joint
};

struct CameraDistributions {
  Uniform latency_ms{20.0, 120.0};
  // What the intrinsic calibration leaves of the lens's distortion.
  Uniform distortion_k1{-0.01, 0.01};
  Uniform distortion_k2{-0.005, 0.005};
  Uniform distortion_p{-0.0005, 0.0005};  // each of p1 and p2
};

struct Distributions {
  std::string source;  // the file they came from; empty: the built-in defaults
  TrialSettings trial;
  FireDistributions fire;
  WindDistributions wind;
  JetDistributions jet;
  InstallationDistributions installation;
  CameraDistributions camera;
};

// Both throw config::ConfigError listing every problem with file, line and
// key: unknown keys and tables, wrong types, values out of range, a low
// above its high.
Distributions load_distributions(const std::filesystem::path& path);
Distributions parse_distributions(std::string_view toml_text, std::string source_name);

// The problems of the distributions against the controller's jet model
// and the world: a draw that would put the world's jet outside what a
// scenario accepts (pressure 0.05 to 5 MPa, drag_scale 0.05 to 10, a
// misalignment of at most 5 degrees). "key: message" each.
std::vector<config::KeyProblem> check_against_model(const Distributions& distributions,
                                                    const geometry::JetParameters& model);

// Every table and key, with types, ranges and the values of `values` as
// their defaults (docs/simulator.md holds their Markdown for the built-in
// defaults, firetrack-campaign --distribution-keys prints it).
std::vector<config::SectionInfo> distributions_sections(const Distributions& values = {});

}  // namespace firetrack::campaign
