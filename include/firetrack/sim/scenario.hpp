#pragma once
// A simulated incident: the world as it really is (the truth), as opposed
// to the controller's configuration (what it believes). Loaded from TOML;
// docs/simulator.md documents every key with its unit and default.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firetrack/config/config_keys.hpp"

namespace firetrack::sim {

struct ScenarioRobot {
  double height_m = 25.0;
  double link_m = 0.6;
  // Installation errors: the true geometric angle is the joint angle plus
  // the controller's believed offset plus these.
  double theta1_zero_error_deg = 0.0;
  double theta2_zero_error_deg = 0.0;
  // Drive limits of both joints.
  double max_speed_dps = 30.0;
  double max_acceleration_dps2 = 60.0;
  double encoder_resolution_deg = 0.001;
  // The drives as real servos: a position loop of finite bandwidth (0:
  // exact), play in the gears, the gears' stiffness against the jet's
  // reaction torque (proportional to the pressure while water flows,
  // positive toward increasing angle), and noise on the encoders.
  double position_bandwidth_hz = 5.0;
  double backlash_deg = 0.03;
  double drive_stiffness_nm_per_deg = 1000.0;
  double joint1_reaction_torque_nm_per_mpa = 8.0;
  double joint2_reaction_torque_nm_per_mpa = 40.0;
  double encoder_noise_deg = 0.001;
};

struct ScenarioCamera {
  int width = 640;
  int height = 360;
  double fps = 25.0;
  double hfov_deg = 59.8;
  double noise_sigma = 2.0;
  // The mounting's error against what the controller believes, degrees:
  // roll, pitch, yaw (CameraMount's convention).
  std::array<double, 3> mount_error_deg{0.0, 0.0, 0.0};
  double latency_ms = 30.0;                                   // capture to delivery
  std::array<double, 5> distortion{0.0, 0.0, 0.0, 0.0, 0.0};  // k1 k2 p1 p2 k3
  // A frame's timestamp against the true middle of its exposure, on the
  // clock the joints are read by: a fixed offset (positive: stamped later)
  // and a jitter drawn evenly within +-timestamp_jitter_ms each frame.
  double timestamp_offset_ms = 15.0;
  double timestamp_jitter_ms = 5.0;
  // Frames the camera exposed but never delivered (a USB or driver queue
  // overrun): the share lost on average, and the mean length of a run of
  // lost frames. Delivered frames keep their sequence numbers and stamps,
  // so a loss shows as a gap in both, as V4L2's sequence counter does.
  double drop_probability = 0.0;
  double drop_burst_frames = 1.0;
};

struct ScenarioWater {
  double pressure_mpa = 0.8;
  // Slow variation of the pressure: fractional amplitude and period.
  double pressure_drift = 0.0;
  double pressure_drift_period_s = 60.0;
  // The nozzle and its jet (docs/simulator.md: a 32 mm smooth bore at
  // 0.8 MPa, about 31 L/s).
  double nozzle_diameter_mm = 32.0;
  double nozzle_velocity_coefficient = 0.96;
  double breakup_coefficient = 8.51;
  // The spray's droplets: Rosin-Rammler by volume, in equal-mass classes.
  double droplet_median_mm = 3.0;
  double droplet_spread = 3.0;
  int droplet_classes = 5;
  double spray_air_coupling = 0.9;
  double spray_air_decay_m = 40.0;
  double spray_cone_deg = 1.0;
  double drag_scale = 1.0;
  // The jet leaves this far off the nozzle's axis: right, up.
  std::array<double, 2> misalignment_deg{0.15, -0.2};
  // The landing's wander: standard deviation at 50 m (along and across
  // the range, each) and its band.
  double turbulence_m = 0.3;
  std::array<double, 2> turbulence_band_hz{1.0, 3.0};
  // The older spelling of [wind] mean_mps, still read.
  std::optional<std::array<double, 2>> wind_mps;
};

// The wind: a mean whose direction swings slowly, and gusts.
struct ScenarioWind {
  std::array<double, 2> mean_mps{0.0, 0.0};
  double gust_mps = 0.3;
  double gust_time_s = 5.0;
  double direction_swing_deg = 15.0;
  double direction_time_s = 240.0;
};

// From the pump to the nozzle.
struct ScenarioSupply {
  double pump_run_up_s = 2.0;
  double pressure_sag = 0.15;
  double pulsation = 0.015;
  double pulsation_hz = 1.5;
  double valve_stroke_s = 2.0;
  double flow_switch_delay_s = 0.5;
  double flow_switch_threshold = 0.3;
  // The supply's pressure with the pump stopped (a mains, a tank above the
  // robot), a share of the pump's at full speed: water flows through an open
  // valve whatever the pump does. 0: no water without the pump.
  double standing_pressure = 0.0;
};

// The ground under the water: how much of the water that falls on it stays
// on its surface (the rest runs off or soaks in) and how fast that dries.
// What stays darkens the ground the visible camera sees (docs/simulator.md).
struct ScenarioGround {
  double water_held_mm = 1.0;
  double drying_mm_per_h = 0.5;
};

// One raising of the fire-alarm panel's relay.
struct ScenarioAlarm {
  double at_s = 0.0;
  std::optional<double> clear_s;  // the panel resets the alarm; absent: never
};

struct ScenarioFire {
  double x_m = 0.0;
  double y_m = 0.0;
  double diameter_m = 0.5;  // burning at ignition
  double start_s = 0.0;     // from the scenario's start
  double flame_height_m = 1.0;
  // Suppression: water counts where it falls at the required application
  // rate or more, and a part of the area goes out once it holds the dose.
  // The required rate is the fire services' critical flow density
  // (docs/simulator.md gives the sources).
  double required_rate_lpm_per_m2 = 4.0;
  double dose_l_per_m2 = 60.0;
  // Deprecated: seconds of water at or above the required rate that put
  // out each part of the area, in place of dose_l_per_m2 (which then does
  // not apply). The old meaning, seconds of the splash on the centre,
  // extended to the whole area.
  std::optional<double> extinguish_dose_s;
  // Growth: the burning area's radius grows this fast while any of it
  // burns, up to max_diameter_m (absent: twice diameter_m).
  double growth_mps = 0.002;
  std::optional<double> max_diameter_m;
  // A part the water has left dries with this time constant; dry to half
  // the dose next to flames, it burns again. dose / reheat_s is the mean
  // rate a part needs to go out: the critical flow density (60 L/m^2 over
  // 900 s is 4 L/(m^2 min)).
  double reheat_s = 900.0;
  std::optional<double> reignite_after_s;  // the whole fire, after going out
  // Hot residue once it is out: embers over the burnt area whose in-band
  // radiance starts at this share of the flames' (0: none) and falls with
  // the time constant residue_cooling_s (IR frames; docs/simulator.md).
  double residue_glow = 0.0;
  double residue_cooling_s = 60.0;
};

// exhaust: a vehicle's or generator's exhaust pipe and its hot plume;
// water_glint: sun glints on rippling water (both flicker in IR frames).
enum class DistractorKind { sun_glare, white_shirt, car, puddle, hot_object, exhaust, water_glint };
std::string_view name(DistractorKind kind);

struct ScenarioDistractor {
  DistractorKind kind = DistractorKind::sun_glare;
  double x_m = 0.0;
  double y_m = 0.0;
  double size_m = 1.0;
  // exhaust: the gas's temperature at the outlet, the outlet's height and
  // the way the pipe points (counter-clockwise from the ground's x axis).
  double temperature_c = 450.0;
  double height_m = 0.8;
  double direction_deg = 0.0;
  // water_glint: a glint's in-band radiance as a share of a flame's, and
  // how often the ripples turn a facet to the sun and away.
  double glint_level = 0.3;
  double ripple_hz = 4.0;
};

enum class FaultKind {
  camera_stall,
  axis_comm_loss,
  filter_stuck,
  flow_lost,
  estop,
  axis_fault,
  camera_failed,
  output_failed,
  frames_corrupted,  // frames arrive, but torn or with a header that does not fit them
  alarm_chatter,     // the fire-alarm line toggles faster than its debounce
  // The valve's body stuck where it is (open, shut or between), whatever
  // its line does; the writes succeed.
  valve_stuck,
  // The valve's output driver stuck at its active level: the valve opens
  // (or stays open) whatever is written, and the writes succeed.
  valve_stuck_energised,
};
std::string_view name(FaultKind kind);

struct ScenarioFault {
  FaultKind kind = FaultKind::camera_stall;
  double at_s = 0.0;
  // How long the fault lasts; absent: until the end.
  std::optional<double> duration_s;
  int axis = 1;  // axis_comm_loss, axis_fault: which joint (1 or 2)
  // output_failed: which output ("valve", "pump", "fire_confirmed_relay",
  // "spraying_relay", "fault_relay", "illuminator").
  std::string output = "valve";
  // alarm_chatter: the line flips to the other level and back every
  // toggle_s, s (shorter than the alarm's debounce, it never lasts).
  double toggle_s = 0.07;
};

// The ambient light over the site: what lights the ground the visible
// camera sees (docs/simulator.md, "Light"). The flames light themselves.
enum class SceneLight { day, dusk, night };
std::string_view name(SceneLight light);

struct Scenario {
  std::string source;  // the file it came from, for messages
  double duration_s = 120.0;
  std::uint64_t seed = 1;
  SceneLight light = SceneLight::day;
  ScenarioRobot robot;
  ScenarioCamera camera;
  ScenarioWater water;
  ScenarioWind wind;
  ScenarioSupply supply;
  ScenarioGround ground;
  // In time order, each cleared before the next is raised; none: the
  // controller is never called out.
  std::vector<ScenarioAlarm> alarms;
  std::vector<ScenarioFire> fires;
  std::vector<ScenarioDistractor> distractors;
  std::vector<ScenarioFault> faults;
};

// Both throw config::ConfigError listing every problem with file, line and
// key: unknown keys and tables, wrong types, values out of range.
Scenario load_scenario(const std::filesystem::path& path);
Scenario parse_scenario(std::string_view toml_text, std::string source_name);

// The scenario as a file load_scenario reads back to the same scenario:
// every key of every table written, defaults too, so that the file does
// not depend on today's defaults. Numbers with 12 significant digits (a
// value with more comes back rounded to them).
std::string scenario_toml(const Scenario& scenario);

// The plain tables of a scenario file ([robot], [camera], [water], [wind],
// [supply], [ground] and each [[fire]]) with their keys, ranges and defaults, from the descriptors
// the reader reads them by (docs/simulator.md lists them). The root's keys and [alarm],
// [[distractor]] and [[fault]] are read by hand: which keys apply depends on the kind, and their
// times on the ones before.
std::vector<config::SectionInfo> scenario_sections();

// The root's keys read by descriptors (today `light`), beside duration_s
// and seed, which are read by hand.
const config::Keys<Scenario>& scenario_root_keys();

}  // namespace firetrack::sim
