#include "firetrack/sim/scenario.hpp"

#include <cstddef>
#include <limits>
#include <sstream>
#include <utility>

#include "firetrack/config/toml_reader.hpp"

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
constexpr std::array<std::string_view, 5> kDistractorNames{"sun_glare", "white_shirt", "car",
                                                           "puddle", "hot_object"};
constexpr std::array<std::string_view, 10> kFaultNames{
    "camera_stall", "axis_comm_loss", "filter_stuck",  "flow_lost",        "estop",
    "axis_fault",   "camera_failed",  "output_failed", "frames_corrupted", "alarm_chatter"};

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

// numbers_or with exact_size always returns N numbers (the fallback has N
// too); the size test only keeps the copy safe.
template <std::size_t N>
void copy_numbers(const std::vector<double>& values, std::array<double, N>& out) {
  if (values.size() != N) return;
  for (std::size_t index = 0; index < N; ++index) out[index] = values[index];
}

template <std::size_t N>
std::vector<double> as_vector(const std::array<double, N>& values) {
  return {values.begin(), values.end()};
}

void read_robot(TableReader& table, ScenarioRobot& robot) {
  robot.height_m = table.number_or("height_m", robot.height_m, NumberRange::between(1.0, 200.0));
  robot.link_m = table.number_or("link_m", robot.link_m, NumberRange::between(0.0, 5.0));
  robot.theta1_zero_error_deg =
      table.number_or("theta1_zero_error_deg", robot.theta1_zero_error_deg, kInstallErrorRange);
  robot.theta2_zero_error_deg =
      table.number_or("theta2_zero_error_deg", robot.theta2_zero_error_deg, kInstallErrorRange);
  robot.max_speed_dps =
      table.number_or("max_speed_dps", robot.max_speed_dps, NumberRange::positive(360.0));
  robot.max_acceleration_dps2 = table.number_or(
      "max_acceleration_dps2", robot.max_acceleration_dps2, NumberRange::positive(3600.0));
  robot.encoder_resolution_deg = table.number_or(
      "encoder_resolution_deg", robot.encoder_resolution_deg, NumberRange::positive(1.0));
  if (robot.link_m >= robot.height_m) {
    table.report("link_m", "must be shorter than height_m: the outlet would reach the ground");
  }
  table.reject_unknown_keys();
}

void read_camera(TableReader& table, ScenarioCamera& camera) {
  camera.width =
      static_cast<int>(table.integer_or("width", camera.width, kMinImageSidePx, kMaxImageSidePx));
  camera.height =
      static_cast<int>(table.integer_or("height", camera.height, kMinImageSidePx, kMaxImageSidePx));
  // Video encoders and 4:2:0 pixel formats need even sides; recorded
  // simulator runs go through them.
  if (camera.width % 2 != 0) table.report("width", "must be even");
  if (camera.height % 2 != 0) table.report("height", "must be even");
  camera.fps = table.number_or("fps", camera.fps, NumberRange::between(1.0, 120.0));
  camera.hfov_deg = table.number_or("hfov_deg", camera.hfov_deg, NumberRange::between(5.0, 170.0));
  camera.noise_sigma =
      table.number_or("noise_sigma", camera.noise_sigma, NumberRange::between(0.0, 50.0));
  copy_numbers(
      table.numbers_or("mount_error_deg", as_vector(camera.mount_error_deg), 3, kInstallErrorRange),
      camera.mount_error_deg);
  camera.latency_ms =
      table.number_or("latency_ms", camera.latency_ms, NumberRange::between(0.0, 1000.0));
  copy_numbers(table.numbers_or("distortion", as_vector(camera.distortion), 5,
                                NumberRange::between(-10.0, 10.0)),
               camera.distortion);
  table.reject_unknown_keys();
}

void read_water(TableReader& table, ScenarioWater& water) {
  water.pressure_mpa =
      table.number_or("pressure_mpa", water.pressure_mpa, NumberRange::between(0.05, 5.0));
  water.pressure_drift =
      table.number_or("pressure_drift", water.pressure_drift, NumberRange::between(0.0, 0.5));
  water.pressure_drift_period_s = table.number_or(
      "pressure_drift_period_s", water.pressure_drift_period_s, NumberRange::between(1.0, 3600.0));
  copy_numbers(
      table.numbers_or("wind_mps", as_vector(water.wind_mps), 2, NumberRange::between(-30.0, 30.0)),
      water.wind_mps);
  water.drag_per_m =
      table.number_or("drag_per_m", water.drag_per_m, NumberRange::between(0.0, 1.0));
  water.nozzle_velocity_coefficient = table.number_or(
      "nozzle_velocity_coefficient", water.nozzle_velocity_coefficient, NumberRange::positive(1.0));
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
  fire.x_m = table.required_number("x_m", kCoordinateRange);
  fire.y_m = table.required_number("y_m", kCoordinateRange);
  fire.diameter_m =
      table.number_or("diameter_m", fire.diameter_m, NumberRange::between(0.05, 20.0));
  fire.start_s = table.number_or("start_s", fire.start_s, kTimeRange);
  check_before_end(table, "start_s", fire.start_s, reading);
  fire.flame_height_m =
      table.number_or("flame_height_m", fire.flame_height_m, NumberRange::positive(30.0));
  fire.extinguish_dose_s =
      table.number_or("extinguish_dose_s", fire.extinguish_dose_s, NumberRange::positive(600.0));
  fire.reignite_after_s =
      table.optional_number("reignite_after_s", NumberRange::positive(kMaxDurationS));
  table.reject_unknown_keys();
  return fire;
}

ScenarioDistractor read_distractor(TableReader& table) {
  ScenarioDistractor distractor;
  if (auto kind = read_kind<DistractorKind>(table, kDistractorNames)) distractor.kind = *kind;
  distractor.x_m = table.required_number("x_m", kCoordinateRange);
  distractor.y_m = table.required_number("y_m", kCoordinateRange);
  distractor.size_m = table.number_or("size_m", distractor.size_m, NumberRange::positive(50.0));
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
  fault.output =
      table.choice_or("output", fault.output,
                      {"valve", "pump", "fire_confirmed_relay", "spraying_relay", "fault_relay"});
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

Scenario read_root(TableReader& root) {
  Reading reading;
  Scenario& scenario = reading.scenario;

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

std::string_view name(FaultKind kind) {
  return name_at(kFaultNames, static_cast<std::size_t>(kind));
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
