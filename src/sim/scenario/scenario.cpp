#include "firetrack/sim/scenario.hpp"

#include <cstddef>
#include <limits>
#include <sstream>
#include <utility>

#include "firetrack/config/read_keys.hpp"

namespace firetrack::sim {

namespace {

using config::NumberRange;
using config::TableReader;
using config::TomlDocument;

// Plausibility bounds (docs/simulator.md lists them): wide enough for any
// incident worth simulating, tight enough to catch a unit mistake
// (milliseconds for seconds, radians for degrees, kPa for MPa).
// A week: long enough for a soak run (docs/reliability.md).
constexpr double kMaxDurationS = 7.0 * 24.0 * 3600.0;
constexpr double kMaxCoordinateM = 500.0;
constexpr double kMaxInstallErrorDeg = 10.0;
constexpr long long kMinImageSidePx = 64;
constexpr long long kMaxImageSidePx = 4096;

// Indexed by the enums' values, so the names and the enums must keep the
// same order; name() and the parsers below both use these lists.
constexpr std::array<std::string_view, 7> kDistractorNames{
    "sun_glare", "white_shirt", "car", "puddle", "hot_object", "exhaust", "water_glint"};
constexpr std::array<std::string_view, 12> kFaultNames{
    "camera_stall", "axis_comm_loss",       "filter_stuck",  "flow_lost",        "estop",
    "axis_fault",   "camera_failed",        "output_failed", "frames_corrupted", "alarm_chatter",
    "valve_stuck",  "valve_stuck_energised"};

constexpr std::array<std::string_view, 3> kLightNames{"day", "dusk", "night"};

const NumberRange kTimeRange = NumberRange::between(0.0, kMaxDurationS);
const NumberRange kCoordinateRange = NumberRange::between(-kMaxCoordinateM, kMaxCoordinateM);
const NumberRange kInstallErrorRange =
    NumberRange::between(-kMaxInstallErrorDeg, kMaxInstallErrorDeg);

template <std::size_t N>
std::string_view name_at(const std::array<std::string_view, N>& names, std::size_t index) {
  return index < N ? names[index] : std::string_view("unknown");
}

// The event times are checked against duration_s, unless duration_s was
// itself wrong: then it has been reported already and the fallback would
// only add echoes of that one mistake.
struct Reading {
  Scenario scenario;
  std::optional<double> end_s;
};

std::string format_seconds(double value) {
  // A stream, not chained string appends: GCC 12 raises a false -Wrestrict
  // on those at -O3 (see config_error.cpp).
  std::ostringstream text;
  text.precision(12);
  text << value;
  return text.str();
}

void check_before_end(TableReader& table, std::string_view key, double time_s,
                      const Reading& reading) {
  if (reading.end_s && time_s > *reading.end_s) {
    table.report(key, "must not be later than duration_s (" + format_seconds(*reading.end_s) +
                          " s), or it never happens");
  }
}

// A required string that must be one of `names`; nullopt (and an issue
// recorded) when it is missing or not one of them.
template <typename Kind, std::size_t N>
std::optional<Kind> read_kind(TableReader& table, const std::array<std::string_view, N>& names) {
  if (!table.has("kind")) {
    table.report("kind", "required key is missing");
    return std::nullopt;
  }
  const std::vector<std::string> allowed(names.begin(), names.end());
  const std::string value = table.choice_or("kind", "", allowed);
  for (std::size_t index = 0; index < N; ++index) {
    if (names[index] == value) return static_cast<Kind>(index);
  }
  return std::nullopt;
}

// A fixed-size array member as an array key of exactly N numbers.
template <typename Struct, std::size_t N>
config::Key<Struct> array_key(std::string key, std::array<double, N> Struct::*member,
                              NumberRange range, std::string unit, std::string doc) {
  return config::numbers<Struct>(
      std::move(key),
      [member](const Struct& value) {
        return std::vector<double>((value.*member).begin(), (value.*member).end());
      },
      [member](Struct& value, const std::vector<double>& read) {
        for (std::size_t index = 0; index < N && index < read.size(); ++index) {
          (value.*member)[index] = read[index];
        }
      },
      N, range, std::move(unit), std::move(doc));
}

const config::Keys<ScenarioRobot>& robot_keys() {
  using Robot = ScenarioRobot;
  static const config::Keys<Robot> keys{
      config::number("height_m", &Robot::height_m, NumberRange::between(1.0, 200.0), "m",
                     "H: the real height of joint 2's axis above the ground"),
      config::number("link_m", &Robot::link_m, NumberRange::between(0.0, 5.0), "m",
                     "L: the real distance from joint 2's axis to the outlet"),
      config::number("theta1_zero_error_deg", &Robot::theta1_zero_error_deg, kInstallErrorRange,
                     "deg", "installation error of joint 1"),
      config::number("theta2_zero_error_deg", &Robot::theta2_zero_error_deg, kInstallErrorRange,
                     "deg", "installation error of joint 2"),
      config::number("max_speed_dps", &Robot::max_speed_dps, NumberRange::positive(360.0), "deg/s",
                     "the axes' top speed"),
      config::number("max_acceleration_dps2", &Robot::max_acceleration_dps2,
                     NumberRange::positive(3600.0), "deg/s^2", "and acceleration"),
      config::number("encoder_resolution_deg", &Robot::encoder_resolution_deg,
                     NumberRange::positive(1.0), "deg", "the joints' reported angles' step"),
      config::number("position_bandwidth_hz", &Robot::position_bandwidth_hz,
                     NumberRange::between(0.0, 200.0), "Hz",
                     "the drives' position loop; 0: exactly on the move's profile"),
      config::number("backlash_deg", &Robot::backlash_deg, NumberRange::between(0.0, 2.0), "deg",
                     "play in each joint's gear, between the encoder and the joint"),
      config::number("drive_stiffness_nm_per_deg", &Robot::drive_stiffness_nm_per_deg,
                     NumberRange::positive(1e7), "N m/deg",
                     "each joint's gear train against a torque on the joint"),
      config::number("joint1_reaction_torque_nm_per_mpa", &Robot::joint1_reaction_torque_nm_per_mpa,
                     NumberRange::between(-5000.0, 5000.0), "N m/MPa",
                     "the jet's reaction on joint 1 while water flows, per MPa"),
      config::number("joint2_reaction_torque_nm_per_mpa", &Robot::joint2_reaction_torque_nm_per_mpa,
                     NumberRange::between(-5000.0, 5000.0), "N m/MPa", "and on joint 2"),
      config::number("encoder_noise_deg", &Robot::encoder_noise_deg, NumberRange::between(0.0, 0.5),
                     "deg", "the encoders' noise, a standard deviation"),
  };
  return keys;
}

const config::Keys<ScenarioCamera>& camera_keys() {
  using Camera = ScenarioCamera;
  static const config::Keys<Camera> keys{
      config::integer("width", &Camera::width, kMinImageSidePx, kMaxImageSidePx, "px",
                      "image width (even)"),
      config::integer("height", &Camera::height, kMinImageSidePx, kMaxImageSidePx, "px",
                      "image height (even)"),
      config::number("fps", &Camera::fps, NumberRange::between(1.0, 120.0), "frames/s",
                     "frame rate"),
      config::number("hfov_deg", &Camera::hfov_deg, NumberRange::between(5.0, 170.0), "deg",
                     "horizontal field of view"),
      config::number("noise_sigma", &Camera::noise_sigma, NumberRange::between(0.0, 50.0), "grey",
                     "sensor noise"),
      array_key("mount_error_deg", &Camera::mount_error_deg, kInstallErrorRange, "deg",
                "the camera's real mounting error: roll, pitch, yaw"),
      config::number("latency_ms", &Camera::latency_ms, NumberRange::between(0.0, 1000.0), "ms",
                     "capture to delivery"),
      array_key("distortion", &Camera::distortion, NumberRange::between(-10.0, 10.0), "",
                "the lens's real distortion: k1, k2, p1, p2, k3"),
      config::number("timestamp_offset_ms", &Camera::timestamp_offset_ms,
                     NumberRange::between(-100.0, 100.0), "ms",
                     "a frame's timestamp after its true exposure, on the joints' clock"),
      config::number("timestamp_jitter_ms", &Camera::timestamp_jitter_ms,
                     NumberRange::between(0.0, 40.0), "ms",
                     "and its jitter, drawn evenly within plus or minus this"),
      config::number("drop_probability", &Camera::drop_probability, NumberRange::between(0.0, 0.9),
                     "", "the share of frames exposed but never delivered, on average"),
      config::number("drop_burst_frames", &Camera::drop_burst_frames,
                     NumberRange::between(1.0, 100.0), "frames",
                     "the mean length of a run of frames lost together"),
  };
  return keys;
}

// [water] wind_mps, the older name of [wind] mean_mps: read, never written
// (the wind is written in [wind]) and without a default of its own.
config::Key<ScenarioWater> wind_alias_key() {
  using Water = ScenarioWater;
  config::Key<Water> key = config::numbers<Water>(
      "wind_mps", [](const Water&) { return std::vector<double>{}; },
      [](Water& water, const std::vector<double>& read) {
        if (read.size() == 2) water.wind_mps = std::array{read[0], read[1]};
      },
      2, NumberRange::between(-30.0, 30.0), "m/s", "the older name of [wind] mean_mps");
  key.get = [](const Water&) -> std::optional<config::KeyValue> { return std::nullopt; };
  return key;
}

const config::Keys<ScenarioWater>& water_keys() {
  using Water = ScenarioWater;
  static const config::Keys<Water> keys{
      config::number("pressure_mpa", &Water::pressure_mpa, NumberRange::between(0.05, 5.0), "MPa",
                     "the real pressure at the nozzle at full flow"),
      config::number("pressure_drift", &Water::pressure_drift, NumberRange::between(0.0, 0.5), "",
                     "its slow swing, a share of it"),
      config::number("pressure_drift_period_s", &Water::pressure_drift_period_s,
                     NumberRange::between(1.0, 3600.0), "s", "the swing's period"),
      config::number("nozzle_diameter_mm", &Water::nozzle_diameter_mm,
                     NumberRange::between(5.0, 150.0), "mm", "the smooth bore's outlet diameter"),
      config::number("nozzle_velocity_coefficient", &Water::nozzle_velocity_coefficient,
                     NumberRange::positive(1.0), "", "the real nozzle's exit speed coefficient"),
      config::number("breakup_coefficient", &Water::breakup_coefficient,
                     NumberRange::between(0.0, 50.0), "",
                     "C in the core's breakup length L = C d We^0.32"),
      config::number("droplet_median_mm", &Water::droplet_median_mm,
                     NumberRange::between(0.1, 10.0), "mm",
                     "the spray's volume median droplet diameter"),
      config::number("droplet_spread", &Water::droplet_spread, NumberRange::between(1.0, 10.0), "",
                     "the Rosin-Rammler exponent of the droplet sizes (larger: narrower)"),
      config::integer("droplet_classes", &Water::droplet_classes, 1, 12, "",
                      "droplet size classes flown, of equal mass"),
      config::number("spray_air_coupling", &Water::spray_air_coupling,
                     NumberRange::between(0.0, 0.99), "",
                     "share of the spray's speed the air in it carries at breakup"),
      config::number("spray_air_decay_m", &Water::spray_air_decay_m, NumberRange::positive(1000.0),
                     "m", "flight distance over which that share falls by e"),
      config::number("spray_cone_deg", &Water::spray_cone_deg, NumberRange::between(0.0, 10.0),
                     "deg", "half-angle the droplets scatter by at breakup"),
      config::number("drag_scale", &Water::drag_scale, NumberRange::between(0.05, 10.0), "",
                     "factor on every droplet's drag coefficient"),
      array_key("misalignment_deg", &Water::misalignment_deg, NumberRange::between(-5.0, 5.0),
                "deg", "the jet's angle off the nozzle axis: right, up"),
      config::number("turbulence_m", &Water::turbulence_m, NumberRange::between(0.0, 5.0), "m",
                     "the landing's wander at 50 m, standard deviation along and across"),
      array_key("turbulence_band_hz", &Water::turbulence_band_hz, NumberRange::between(0.01, 20.0),
                "Hz", "the wander's band: lowest, highest"),
      wind_alias_key(),
      config::retired<Water>("drag_per_m",
                             "retired: the world's jet has its own physics; scale its drag with "
                             "drag_scale (docs/simulator.md)"),
  };
  return keys;
}

const config::Keys<ScenarioWind>& wind_keys() {
  using Wind = ScenarioWind;
  static const config::Keys<Wind> keys{
      array_key("mean_mps", &Wind::mean_mps, NumberRange::between(-30.0, 30.0), "m/s",
                "the mean wind, x and y"),
      config::number("gust_mps", &Wind::gust_mps, NumberRange::between(0.0, 15.0), "m/s",
                     "gusts' standard deviation, each component"),
      config::number("gust_time_s", &Wind::gust_time_s, NumberRange::positive(600.0), "s",
                     "how long a gust lasts (its correlation time)"),
      config::number("direction_swing_deg", &Wind::direction_swing_deg,
                     NumberRange::between(0.0, 180.0), "deg",
                     "the mean's direction: standard deviation of its swing"),
      config::number("direction_time_s", &Wind::direction_time_s, NumberRange::positive(86400.0),
                     "s", "and the swing's correlation time"),
  };
  return keys;
}

const config::Keys<ScenarioSupply>& supply_keys() {
  using Supply = ScenarioSupply;
  static const config::Keys<Supply> keys{
      config::number("pump_run_up_s", &Supply::pump_run_up_s, NumberRange::between(0.0, 60.0), "s",
                     "the pump from standstill to full speed, and back"),
      config::number("pressure_sag", &Supply::pressure_sag, NumberRange::between(0.0, 0.6), "",
                     "the pump's pressure fall from no flow to full flow, a share"),
      config::number("pulsation", &Supply::pulsation, NumberRange::between(0.0, 0.5), "",
                     "the pressure's pulsation, a share of it"),
      config::number("pulsation_hz", &Supply::pulsation_hz, NumberRange::between(0.01, 20.0), "Hz",
                     "its frequency"),
      config::number("valve_stroke_s", &Supply::valve_stroke_s, NumberRange::between(0.0, 30.0),
                     "s", "the valve from shut to fully open, and back"),
      config::number("flow_switch_delay_s", &Supply::flow_switch_delay_s,
                     NumberRange::between(0.0, 10.0), "s",
                     "the flow switch answers a change this long after it"),
      config::number("flow_switch_threshold", &Supply::flow_switch_threshold,
                     NumberRange::between(0.01, 1.0), "",
                     "the share of full flow that closes the flow switch"),
      config::number("standing_pressure", &Supply::standing_pressure,
                     NumberRange::between(0.0, 1.0), "",
                     "the supply's pressure with the pump stopped (a mains, a tank above), a "
                     "share of the pump's; 0: no water without the pump"),
  };
  return keys;
}

const config::Keys<ScenarioGround>& ground_keys() {
  using Ground = ScenarioGround;
  static const config::Keys<Ground> keys{
      config::number("water_held_mm", &Ground::water_held_mm, NumberRange::between(0.01, 50.0),
                     "mm", "the water the surface keeps where the jet fell; the rest runs off"),
      config::number("drying_mm_per_h", &Ground::drying_mm_per_h, NumberRange::between(0.0, 100.0),
                     "mm/h", "how fast that water dries; 0: never"),
  };
  return keys;
}

const config::Keys<ScenarioFire>& fire_keys() {
  using Fire = ScenarioFire;
  static const config::Keys<Fire> keys{
      config::number("x_m", &Fire::x_m, kCoordinateRange, "m", "the fire's centre, x").required(),
      config::number("y_m", &Fire::y_m, kCoordinateRange, "m", "and y").required(),
      config::number("diameter_m", &Fire::diameter_m, NumberRange::between(0.05, 20.0), "m",
                     "the pan's diameter"),
      config::number("start_s", &Fire::start_s, kTimeRange, "s", "when it starts burning"),
      config::number("flame_height_m", &Fire::flame_height_m, NumberRange::positive(30.0), "m",
                     "its flames' height"),
      config::number("required_rate_lpm_per_m2", &Fire::required_rate_lpm_per_m2,
                     NumberRange::between(0.0, 1000.0), "L/(m^2 min)",
                     "water counts where it falls at this rate or more"),
      config::number("dose_l_per_m2", &Fire::dose_l_per_m2, NumberRange::positive(10000.0), "L/m^2",
                     "water that puts out each part of the area"),
      config::number<Fire>(
          "extinguish_dose_s",
          [](const Fire& fire) -> std::optional<double> { return fire.extinguish_dose_s; },
          [](Fire& fire, double value) { fire.extinguish_dose_s = value; },
          NumberRange::positive(600.0), "s",
          "deprecated: seconds of water at the required rate that put out each part, in place "
          "of dose_l_per_m2; absent: dose_l_per_m2 applies"),
      config::number("growth_mps", &Fire::growth_mps, NumberRange::between(0.0, 1.0), "m/s",
                     "the burning area's radius grows this fast while it burns"),
      config::number<Fire>(
          "max_diameter_m",
          [](const Fire& fire) -> std::optional<double> { return fire.max_diameter_m; },
          [](Fire& fire, double value) { fire.max_diameter_m = value; },
          NumberRange::between(0.05, 40.0), "m",
          "the growth stops at this diameter; absent: twice diameter_m"),
      config::number("reheat_s", &Fire::reheat_s, NumberRange::positive(3600.0), "s",
                     "a part the water has left dries with this time constant"),
      config::number<Fire>(
          "reignite_after_s",
          [](const Fire& fire) -> std::optional<double> { return fire.reignite_after_s; },
          [](Fire& fire, double value) { fire.reignite_after_s = value; },
          NumberRange::positive(kMaxDurationS), "s",
          "it burns again this long after going out; absent: never"),
      config::number("residue_glow", &Fire::residue_glow, NumberRange::between(0.0, 1.0), "",
                     "embers once it is out: their in-band radiance as a share of the flames'"),
      config::number("residue_cooling_s", &Fire::residue_cooling_s,
                     NumberRange::between(1.0, 3600.0), "s",
                     "the embers' radiance falls with this time constant"),
  };
  return keys;
}

void read_robot(TableReader& table, ScenarioRobot& robot) {
  config::read_keys(table, robot_keys(), robot);
  if (robot.link_m >= robot.height_m) {
    table.report("link_m", "must be shorter than height_m: the outlet would reach the ground");
  }
  table.reject_unknown_keys();
}

void read_camera(TableReader& table, ScenarioCamera& camera) {
  config::read_keys(table, camera_keys(), camera);
  // Video encoders and 4:2:0 pixel formats need even sides; recorded
  // simulator runs go through them.
  if (camera.width % 2 != 0) table.report("width", "must be even");
  if (camera.height % 2 != 0) table.report("height", "must be even");
  table.reject_unknown_keys();
}

void read_water(TableReader& table, ScenarioWater& water) {
  config::read_keys(table, water_keys(), water);
  if (water.turbulence_band_hz[0] > water.turbulence_band_hz[1]) {
    table.report("turbulence_band_hz", "the lowest frequency must not be above the highest");
  }
  table.reject_unknown_keys();
}

void read_wind(TableReader& table, ScenarioWind& wind, bool water_has_wind) {
  if (water_has_wind && table.has("mean_mps")) {
    table.report("mean_mps", "the wind is also given as [water] wind_mps: give it once");
  }
  config::read_keys(table, wind_keys(), wind);
  table.reject_unknown_keys();
}

void read_supply(TableReader& table, ScenarioSupply& supply) {
  config::read_keys(table, supply_keys(), supply);
  table.reject_unknown_keys();
}

void read_ground(TableReader& table, ScenarioGround& ground) {
  config::read_keys(table, ground_keys(), ground);
  table.reject_unknown_keys();
}

void read_alarm(TableReader& table, Reading& reading) {
  const std::optional<double> at_s = table.optional_number("at_s", kTimeRange);
  const std::optional<double> clear_s = table.optional_number("clear_s", kTimeRange);
  if (at_s) check_before_end(table, "at_s", *at_s, reading);
  if (clear_s) check_before_end(table, "clear_s", *clear_s, reading);
  // A wrong at_s has been reported already; only a missing one is news.
  if (clear_s && !table.has("at_s")) {
    table.report("clear_s", "needs at_s: there is no alarm to clear");
  } else if (at_s && clear_s && !(*clear_s > *at_s)) {
    table.report("clear_s", "must be later than at_s");
  }
  table.reject_unknown_keys();
  // An [alarm] without at_s is no alarm (as with no [alarm] at all).
  if (!at_s) return;
  std::vector<ScenarioAlarm>& alarms = reading.scenario.alarms;
  if (!alarms.empty()) {
    const ScenarioAlarm& previous = alarms.back();
    if (!previous.clear_s) {
      table.report("at_s", "the alarm before it is never cleared (give it clear_s)");
    } else if (!(*at_s > *previous.clear_s)) {
      table.report("at_s", "must be later than the clear_s of the alarm before it (" +
                               format_seconds(*previous.clear_s) + " s)");
    }
  }
  alarms.push_back({*at_s, clear_s});
}

ScenarioFire read_fire(TableReader& table, const Reading& reading) {
  ScenarioFire fire;
  config::read_keys(table, fire_keys(), fire);
  check_before_end(table, "start_s", fire.start_s, reading);
  if (fire.extinguish_dose_s && table.has("dose_l_per_m2")) {
    table.report("extinguish_dose_s",
                 "give dose_l_per_m2 or the deprecated extinguish_dose_s, not both");
  }
  if (fire.max_diameter_m && *fire.max_diameter_m < fire.diameter_m) {
    table.report("max_diameter_m", "must be at least diameter_m: the fire would shrink");
  }
  table.reject_unknown_keys();
  return fire;
}

ScenarioDistractor read_distractor(TableReader& table) {
  ScenarioDistractor distractor;
  if (auto kind = read_kind<DistractorKind>(table, kDistractorNames)) distractor.kind = *kind;
  distractor.x_m = table.required_number("x_m", kCoordinateRange);
  distractor.y_m = table.required_number("y_m", kCoordinateRange);
  distractor.size_m = table.number_or("size_m", distractor.size_m, NumberRange::positive(50.0));
  if (distractor.kind == DistractorKind::exhaust) {
    distractor.temperature_c = table.number_or("temperature_c", distractor.temperature_c,
                                               NumberRange::between(50.0, 1000.0));
    distractor.height_m =
        table.number_or("height_m", distractor.height_m, NumberRange::between(0.0, 10.0));
    distractor.direction_deg = table.number_or("direction_deg", distractor.direction_deg,
                                               NumberRange::between(-360.0, 360.0));
  } else if (distractor.kind == DistractorKind::water_glint) {
    distractor.glint_level =
        table.number_or("glint_level", distractor.glint_level, NumberRange::between(0.0, 1.0));
    distractor.ripple_hz =
        table.number_or("ripple_hz", distractor.ripple_hz, NumberRange::between(0.1, 30.0));
  }
  table.reject_unknown_keys();
  return distractor;
}

ScenarioFault read_fault(TableReader& table, const Reading& reading) {
  ScenarioFault fault;
  const std::optional<FaultKind> kind = read_kind<FaultKind>(table, kFaultNames);
  if (kind) fault.kind = *kind;
  fault.at_s = table.required_number("at_s", kTimeRange);
  check_before_end(table, "at_s", fault.at_s, reading);
  fault.duration_s = table.optional_number("duration_s", NumberRange::positive(kMaxDurationS));
  fault.axis = static_cast<int>(table.integer_or("axis", fault.axis, 1, 2));
  // An axis on any other fault is a mistake in the file, not a detail to
  // ignore: its author expected it to mean something.
  if (kind && *kind != FaultKind::axis_comm_loss && *kind != FaultKind::axis_fault &&
      table.has("axis")) {
    table.report("axis", "only applies to kind = \"axis_comm_loss\" or \"axis_fault\"");
  }
  fault.output = table.choice_or(
      "output", fault.output,
      {"valve", "pump", "fire_confirmed_relay", "spraying_relay", "fault_relay", "illuminator"});
  if (kind && *kind != FaultKind::output_failed && table.has("output")) {
    table.report("output", "only applies to kind = \"output_failed\"");
  }
  fault.toggle_s = table.number_or("toggle_s", fault.toggle_s, NumberRange::positive(10.0));
  if (kind && *kind != FaultKind::alarm_chatter && table.has("toggle_s")) {
    table.report("toggle_s", "only applies to kind = \"alarm_chatter\"");
  }
  table.reject_unknown_keys();
  return fault;
}

}  // namespace

const config::Keys<Scenario>& scenario_root_keys() {
  static const config::Keys<Scenario> keys{
      config::choice<Scenario, SceneLight>(
          "light", &Scenario::light,
          {{"day", SceneLight::day}, {"dusk", SceneLight::dusk}, {"night", SceneLight::night}},
          "the ambient light over the site: \"day\", \"dusk\" or \"night\""),
  };
  return keys;
}

namespace {

Scenario read_root(TableReader& root) {
  Reading reading;
  Scenario& scenario = reading.scenario;
  config::read_keys(root, scenario_root_keys(), scenario);

  const std::optional<double> duration =
      root.optional_number("duration_s", NumberRange::positive(kMaxDurationS));
  scenario.duration_s = duration.value_or(scenario.duration_s);
  if (duration || !root.has("duration_s")) reading.end_s = scenario.duration_s;
  // TOML integers are signed 64-bit, hence the upper bound.
  scenario.seed = static_cast<std::uint64_t>(root.integer_or(
      "seed", static_cast<long long>(scenario.seed), 0, std::numeric_limits<long long>::max()));

  if (auto robot = root.optional_table("robot")) read_robot(*robot, scenario.robot);
  if (auto camera = root.optional_table("camera")) read_camera(*camera, scenario.camera);
  if (auto water = root.optional_table("water")) read_water(*water, scenario.water);
  if (scenario.water.wind_mps) scenario.wind.mean_mps = *scenario.water.wind_mps;
  if (auto wind = root.optional_table("wind")) {
    read_wind(*wind, scenario.wind, scenario.water.wind_mps.has_value());
  }
  if (auto supply = root.optional_table("supply")) read_supply(*supply, scenario.supply);
  if (auto ground = root.optional_table("ground")) read_ground(*ground, scenario.ground);
  for (TableReader& alarm : root.table_or_array("alarm")) read_alarm(alarm, reading);
  for (TableReader& fire : root.table_array("fire")) {
    scenario.fires.push_back(read_fire(fire, reading));
  }
  for (TableReader& distractor : root.table_array("distractor")) {
    scenario.distractors.push_back(read_distractor(distractor));
  }
  for (TableReader& fault : root.table_array("fault")) {
    scenario.faults.push_back(read_fault(fault, reading));
  }
  return scenario;
}

}  // namespace

std::string_view name(DistractorKind kind) {
  return name_at(kDistractorNames, static_cast<std::size_t>(kind));
}

std::string_view name(SceneLight light) {
  return name_at(kLightNames, static_cast<std::size_t>(light));
}

std::string_view name(FaultKind kind) {
  return name_at(kFaultNames, static_cast<std::size_t>(kind));
}

std::vector<config::SectionInfo> scenario_sections() {
  const std::string doc = "docs/simulator.md";
  return {{"robot", doc, config::describe_keys(robot_keys(), ScenarioRobot{})},
          {"camera", doc, config::describe_keys(camera_keys(), ScenarioCamera{})},
          {"water", doc, config::describe_keys(water_keys(), ScenarioWater{})},
          {"wind", doc, config::describe_keys(wind_keys(), ScenarioWind{})},
          {"supply", doc, config::describe_keys(supply_keys(), ScenarioSupply{})},
          {"ground", doc, config::describe_keys(ground_keys(), ScenarioGround{})},
          {"fire", doc, config::describe_keys(fire_keys(), ScenarioFire{})}};
}

namespace {

// `key = value` for every key of a table that has a value in `value`.
template <typename Struct>
void write_keys(std::ostringstream& text, const config::Keys<Struct>& keys, const Struct& value) {
  for (const config::Key<Struct>& key : keys) {
    if (key.info.kind == config::KeyKind::retired) continue;
    if (const std::optional<config::KeyValue> current = key.get(value)) {
      text << key.info.key << " = " << config::toml_text(*current) << "\n";
    }
  }
}

std::string quoted(std::string_view text) { return config::toml_text(std::string(text)); }

}  // namespace

std::string scenario_toml(const Scenario& scenario) {
  std::ostringstream text;
  text << "duration_s = " << config::toml_text(scenario.duration_s) << "\n";
  text << "seed = " << scenario.seed << "\n";
  write_keys(text, scenario_root_keys(), scenario);
  text << "\n[robot]\n";
  write_keys(text, robot_keys(), scenario.robot);
  text << "\n[camera]\n";
  write_keys(text, camera_keys(), scenario.camera);
  text << "\n[water]\n";
  write_keys(text, water_keys(), scenario.water);
  text << "\n[wind]\n";
  write_keys(text, wind_keys(), scenario.wind);
  text << "\n[supply]\n";
  write_keys(text, supply_keys(), scenario.supply);
  text << "\n[ground]\n";
  write_keys(text, ground_keys(), scenario.ground);
  for (const ScenarioAlarm& alarm : scenario.alarms) {
    text << "\n[[alarm]]\nat_s = " << config::toml_text(alarm.at_s) << "\n";
    if (alarm.clear_s) text << "clear_s = " << config::toml_text(*alarm.clear_s) << "\n";
  }
  for (const ScenarioFire& fire : scenario.fires) {
    text << "\n[[fire]]\n";
    // The reader takes dose_l_per_m2 or the deprecated extinguish_dose_s,
    // never both: a fire in seconds is written without the litres.
    config::Keys<ScenarioFire> keys = fire_keys();
    const char* left_out = fire.extinguish_dose_s ? "dose_l_per_m2" : "extinguish_dose_s";
    std::erase_if(keys, [&](const auto& key) { return key.info.key == left_out; });
    write_keys(text, keys, fire);
  }
  for (const ScenarioDistractor& distractor : scenario.distractors) {
    text << "\n[[distractor]]\nkind = " << quoted(name(distractor.kind))
         << "\nx_m = " << config::toml_text(distractor.x_m)
         << "\ny_m = " << config::toml_text(distractor.y_m)
         << "\nsize_m = " << config::toml_text(distractor.size_m) << "\n";
    if (distractor.kind == DistractorKind::exhaust) {
      text << "temperature_c = " << config::toml_text(distractor.temperature_c)
           << "\nheight_m = " << config::toml_text(distractor.height_m)
           << "\ndirection_deg = " << config::toml_text(distractor.direction_deg) << "\n";
    } else if (distractor.kind == DistractorKind::water_glint) {
      text << "glint_level = " << config::toml_text(distractor.glint_level)
           << "\nripple_hz = " << config::toml_text(distractor.ripple_hz) << "\n";
    }
  }
  for (const ScenarioFault& fault : scenario.faults) {
    text << "\n[[fault]]\nkind = " << quoted(name(fault.kind))
         << "\nat_s = " << config::toml_text(fault.at_s) << "\n";
    if (fault.duration_s) text << "duration_s = " << config::toml_text(*fault.duration_s) << "\n";
    // Only where the kind reads it: the reader refuses it anywhere else.
    if (fault.kind == FaultKind::axis_comm_loss || fault.kind == FaultKind::axis_fault) {
      text << "axis = " << fault.axis << "\n";
    }
    if (fault.kind == FaultKind::output_failed) text << "output = " << quoted(fault.output) << "\n";
    if (fault.kind == FaultKind::alarm_chatter) {
      text << "toggle_s = " << config::toml_text(fault.toggle_s) << "\n";
    }
  }
  return text.str();
}

Scenario load_scenario(const std::filesystem::path& path) {
  TomlDocument document = TomlDocument::load(path);
  Scenario scenario = config::read_document(document, read_root);
  scenario.source = path.string();
  return scenario;
}

Scenario parse_scenario(std::string_view toml_text, std::string source_name) {
  TomlDocument document = TomlDocument::parse(toml_text, source_name);
  Scenario scenario = config::read_document(document, read_root);
  scenario.source = std::move(source_name);
  return scenario;
}

}  // namespace firetrack::sim
