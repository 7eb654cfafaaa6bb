// The draw of a trial's world: one row per distribution and the scenario
// key it sets, in the one table below; then the fire's position, which
// depends on the jet and the wind drawn.

#include "firetrack/campaign/trial_draw.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include "firetrack/campaign/trial_random.hpp"
#include "firetrack/campaign/world_reach.hpp"
#include "firetrack/geometry/angles.hpp"

namespace firetrack::campaign {
namespace {

// Positions drawn for the fire before giving up on one within reach.
constexpr int kMaxFireAttempts = 64;

// A value as the scenario file writes it back (12 significant digits)
// only when it has no more than that: 9 digits, far finer than any of
// these distributions matter, keep the trial's file and its draw equal.
double rounded(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return std::strtod(text, nullptr);
}

using Apply = void (*)(sim::Scenario&, double, const geometry::JetParameters&);

// One distribution, the scenario key its draw sets, and how; `apply` null
// where the world has no such key yet (the draw is kept, and listed as not
// yet applied, so that wiring the key later leaves every other draw as it
// is: each row has its own random stream, named by `sets`).
struct DrawRow {
  const char* distribution;
  const Uniform& (*range)(const Distributions&);
  const char* sets;
  Apply apply;
};

sim::ScenarioFire& fire(sim::Scenario& scenario) { return scenario.fires.front(); }

// The lens's true distortion: the believed one (the configuration's) and
// what its calibration left.
void add_residual(double& coefficient, double residual) {
  coefficient = rounded(coefficient + residual);
}

// A vector as size then direction: the size row sets it along its first
// component, the direction row turns it.
void turn(std::array<double, 2>& vector, double direction_deg) {
  const double size = std::hypot(vector[0], vector[1]);
  const double radians = geometry::radians_from_degrees(direction_deg);
  vector = {rounded(size * std::cos(radians)), rounded(size * std::sin(radians))};
}

void set_wind_speed(sim::Scenario& s, double speed_mps, const geometry::JetParameters&) {
  s.wind.mean_mps = {speed_mps, 0.0};
}

void turn_wind(sim::Scenario& s, double direction_deg, const geometry::JetParameters&) {
  turn(s.wind.mean_mps, direction_deg);
}

// Gusts in proportion to the mean wind (after its speed's row): the
// turbulence intensity times the speed. The scenario reader's bound on
// gust_mps caps it.
constexpr double kMaxGustMps = 15.0;

void set_gusts_by_intensity(sim::Scenario& s, double intensity, const geometry::JetParameters&) {
  const double speed_mps = std::hypot(s.wind.mean_mps[0], s.wind.mean_mps[1]);
  s.wind.gust_mps = rounded(std::min(intensity * speed_mps, kMaxGustMps));
}

// Light air still gusts: the gusts' least standard deviation.
void at_least_calm_gusts(sim::Scenario& s, double calm_mps, const geometry::JetParameters&) {
  s.wind.gust_mps = rounded(std::min(std::max(s.wind.gust_mps, calm_mps), kMaxGustMps));
}

// The misalignment's direction about the nozzle's axis: 0 to the right, 90 up.
void set_misalignment(sim::Scenario& s, double angle_deg, const geometry::JetParameters&) {
  s.water.misalignment_deg = {angle_deg, 0.0};
}

void turn_misalignment(sim::Scenario& s, double direction_deg, const geometry::JetParameters&) {
  turn(s.water.misalignment_deg, direction_deg);
}

const std::vector<DrawRow>& draw_table() {
  using D = Distributions;
  using J = geometry::JetParameters;
  static const std::vector<DrawRow> rows{
      {"fire.diameter_m", [](const D& d) -> const Uniform& { return d.fire.diameter_m; },
       "fire.diameter_m", [](sim::Scenario& s, double v, const J&) { fire(s).diameter_m = v; }},
      {"wind.speed_mps", [](const D& d) -> const Uniform& { return d.wind.speed_mps; },
       "wind.mean_mps", set_wind_speed},
      {"wind.direction_deg", [](const D& d) -> const Uniform& { return d.wind.direction_deg; },
       "wind.mean_mps.direction", turn_wind},
      {"wind.turbulence_intensity",
       [](const D& d) -> const Uniform& { return d.wind.turbulence_intensity; }, "wind.gust_mps",
       set_gusts_by_intensity},
      {"wind.calm_gust_mps", [](const D& d) -> const Uniform& { return d.wind.calm_gust_mps; },
       "wind.gust_mps.calm", at_least_calm_gusts},
      {"wind.gust_period_s", [](const D& d) -> const Uniform& { return d.wind.gust_period_s; },
       "wind.gust_time_s", [](sim::Scenario& s, double v, const J&) { s.wind.gust_time_s = v; }},
      {"jet.drag_factor", [](const D& d) -> const Uniform& { return d.jet.drag_factor; },
       "water.drag_scale", [](sim::Scenario& s, double v, const J&) { s.water.drag_scale = v; }},
      {"jet.velocity_coefficient",
       [](const D& d) -> const Uniform& { return d.jet.velocity_coefficient; },
       "water.nozzle_velocity_coefficient",
       [](sim::Scenario& s, double v, const J&) { s.water.nozzle_velocity_coefficient = v; }},
      {"jet.pressure_factor", [](const D& d) -> const Uniform& { return d.jet.pressure_factor; },
       "water.pressure_mpa",
       [](sim::Scenario& s, double v, const J& model) {
         s.water.pressure_mpa = rounded(v * model.pressure_mpa);
       }},
      {"jet.misalignment_deg", [](const D& d) -> const Uniform& { return d.jet.misalignment_deg; },
       "water.misalignment_deg", set_misalignment},
      {"jet.misalignment_direction_deg",
       [](const D& d) -> const Uniform& { return d.jet.misalignment_direction_deg; },
       "water.misalignment_deg.direction", turn_misalignment},
      {"jet.valve_stroke_s", [](const D& d) -> const Uniform& { return d.jet.valve_stroke_s; },
       "supply.valve_stroke_s",
       [](sim::Scenario& s, double v, const J&) { s.supply.valve_stroke_s = v; }},
      {"installation.joint_zero_error_deg",
       [](const D& d) -> const Uniform& { return d.installation.joint_zero_error_deg; },
       "robot.theta1_zero_error_deg",
       [](sim::Scenario& s, double v, const J&) { s.robot.theta1_zero_error_deg = v; }},
      {"installation.joint_zero_error_deg",
       [](const D& d) -> const Uniform& { return d.installation.joint_zero_error_deg; },
       "robot.theta2_zero_error_deg",
       [](sim::Scenario& s, double v, const J&) { s.robot.theta2_zero_error_deg = v; }},
      {"installation.mount_error_deg",
       [](const D& d) -> const Uniform& { return d.installation.mount_error_deg; },
       "camera.mount_error_deg[0]",
       [](sim::Scenario& s, double v, const J&) { s.camera.mount_error_deg[0] = v; }},
      {"installation.mount_error_deg",
       [](const D& d) -> const Uniform& { return d.installation.mount_error_deg; },
       "camera.mount_error_deg[1]",
       [](sim::Scenario& s, double v, const J&) { s.camera.mount_error_deg[1] = v; }},
      {"installation.mount_error_deg",
       [](const D& d) -> const Uniform& { return d.installation.mount_error_deg; },
       "camera.mount_error_deg[2]",
       [](sim::Scenario& s, double v, const J&) { s.camera.mount_error_deg[2] = v; }},
      {"installation.backlash_deg",
       [](const D& d) -> const Uniform& { return d.installation.backlash_deg; },
       "robot.backlash_deg",
       [](sim::Scenario& s, double v, const J&) { s.robot.backlash_deg = v; }},
      {"camera.latency_ms", [](const D& d) -> const Uniform& { return d.camera.latency_ms; },
       "camera.latency_ms", [](sim::Scenario& s, double v, const J&) { s.camera.latency_ms = v; }},
      {"camera.distortion_k1", [](const D& d) -> const Uniform& { return d.camera.distortion_k1; },
       "camera.distortion[0]",
       [](sim::Scenario& s, double v, const J&) { add_residual(s.camera.distortion[0], v); }},
      {"camera.distortion_k2", [](const D& d) -> const Uniform& { return d.camera.distortion_k2; },
       "camera.distortion[1]",
       [](sim::Scenario& s, double v, const J&) { add_residual(s.camera.distortion[1], v); }},
      {"camera.distortion_p", [](const D& d) -> const Uniform& { return d.camera.distortion_p; },
       "camera.distortion[2]",
       [](sim::Scenario& s, double v, const J&) { add_residual(s.camera.distortion[2], v); }},
      {"camera.distortion_p", [](const D& d) -> const Uniform& { return d.camera.distortion_p; },
       "camera.distortion[3]",
       [](sim::Scenario& s, double v, const J&) { add_residual(s.camera.distortion[3], v); }},
  };
  return rows;
}

// The world as the controller believes it, before any draw: its robot and
// camera, one fire, the alarm.
sim::Scenario believed_world(const Distributions& distributions, const app::FiretrackConfig& config,
                             std::uint64_t seed) {
  sim::Scenario scenario;
  scenario.duration_s = distributions.trial.duration_s;
  scenario.seed = seed;
  scenario.robot.height_m = config.robot.height_m;
  scenario.robot.link_m = config.robot.link_m;
  scenario.camera.width = config.camera.width_px;
  scenario.camera.height = config.camera.height_px;
  scenario.camera.hfov_deg = rounded(geometry::degrees_from_radians(
      2.0 * std::atan(0.5 * config.camera.width_px / config.camera.fx_px)));
  const geometry::Distortion& lens = config.camera.distortion;
  scenario.camera.distortion = {lens.k1, lens.k2, lens.p1, lens.p2, lens.k3};
  scenario.alarms.push_back({distributions.trial.alarm_at_s, std::nullopt});
  scenario.fires.emplace_back();
  return scenario;
}

// Uniform over the monitoring area (the scan's sector, from its nearest
// range out to the monitoring radius) where it lies within the share of
// the jet's reach in its direction: positions drawn until one does.
DrawnFire place_fire(sim::Scenario& scenario, const Distributions& distributions,
                     const app::FiretrackConfig& config, std::uint64_t seed) {
  UnitRandom random(seed, "fire.position");
  const control::ScanConfig& scan = config.control.scan;
  const double azimuth_min_deg = scan.azimuth_min_deg + config.robot.joint1_zero_offset_deg;
  const double azimuth_max_deg = scan.azimuth_max_deg + config.robot.joint1_zero_offset_deg;
  const double inner_m = scan.min_range_m;
  const double outer_m = config.limits.monitoring_radius_m;
  DrawnFire drawn;
  for (drawn.attempts = 1;; ++drawn.attempts) {
    drawn.azimuth_deg =
        rounded(azimuth_min_deg + random.next() * (azimuth_max_deg - azimuth_min_deg));
    // Area-uniform: the square of the range is uniform.
    const double share = random.next();
    drawn.range_m =
        rounded(std::sqrt(inner_m * inner_m + share * (outer_m * outer_m - inner_m * inner_m)));
    drawn.reach_m = measure_reach_m(scenario, config, drawn.azimuth_deg).value_or(0.0);
    const double reachable_m = distributions.fire.reach_share * drawn.reach_m;
    if (drawn.range_m <= reachable_m) break;
    if (drawn.attempts == kMaxFireAttempts) {
      drawn.within_reach = false;
      drawn.range_m = rounded(std::max(reachable_m, 0.0));
      break;
    }
  }
  const double radians = geometry::radians_from_degrees(drawn.azimuth_deg);
  fire(scenario).x_m = rounded(drawn.range_m * std::cos(radians));
  fire(scenario).y_m = rounded(drawn.range_m * std::sin(radians));
  return drawn;
}

}  // namespace

TrialDraw draw_trial(const Distributions& distributions, const app::FiretrackConfig& config,
                     std::uint64_t campaign_seed, std::size_t index) {
  TrialDraw draw;
  draw.index = index;
  draw.seed = trial_seed(campaign_seed, index);
  draw.scenario = believed_world(distributions, config, draw.seed);
  for (const DrawRow& row : draw_table()) {
    UnitRandom random(draw.seed, row.sets);
    DrawnValue value;
    value.distribution = row.distribution;
    value.drawn = rounded(row.range(distributions).at(random.next()));
    value.sets = row.sets;
    value.applied = row.apply != nullptr;
    if (row.apply) {
      row.apply(draw.scenario, value.drawn, config.jet);
    }
    draw.values.push_back(std::move(value));
  }
  draw.fire = place_fire(draw.scenario, distributions, config, draw.seed);
  return draw;
}

std::vector<std::string> not_yet_applied() {
  std::vector<std::string> pending;
  for (const DrawRow& row : draw_table()) {
    if (!row.apply) pending.push_back(std::string(row.distribution) + " -> " + row.sets);
  }
  return pending;
}

nlohmann::json to_json(const TrialDraw& draw) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const DrawnValue& value : draw.values) {
    nlohmann::json entry{
        {"distribution", value.distribution}, {"drawn", value.drawn}, {"sets", value.sets}};
    if (!value.applied) entry["not_yet_applied"] = true;
    parameters.push_back(std::move(entry));
  }
  const sim::Scenario& world = draw.scenario;
  const sim::ScenarioFire& fire = world.fires.front();
  // What the draws set, as the scenario has it.
  nlohmann::json set{{"fire_diameter_m", fire.diameter_m},
                     {"wind_mps", world.wind.mean_mps},
                     {"gust_mps", world.wind.gust_mps},
                     {"gust_time_s", world.wind.gust_time_s},
                     {"drag_scale", world.water.drag_scale},
                     {"misalignment_deg", world.water.misalignment_deg},
                     {"valve_stroke_s", world.supply.valve_stroke_s},
                     {"nozzle_velocity_coefficient", world.water.nozzle_velocity_coefficient},
                     {"pressure_mpa", world.water.pressure_mpa},
                     {"theta1_zero_error_deg", world.robot.theta1_zero_error_deg},
                     {"theta2_zero_error_deg", world.robot.theta2_zero_error_deg},
                     {"mount_error_deg", world.camera.mount_error_deg},
                     {"latency_ms", world.camera.latency_ms},
                     {"distortion", world.camera.distortion}};
  return {{"index", draw.index},
          {"seed", draw.seed},
          {"parameters", std::move(parameters)},
          {"world", std::move(set)},
          {"fire",
           {{"x_m", fire.x_m},
            {"y_m", fire.y_m},
            {"azimuth_deg", draw.fire.azimuth_deg},
            {"range_m", draw.fire.range_m},
            {"reach_m", draw.fire.reach_m},
            {"attempts", draw.fire.attempts},
            {"within_reach", draw.fire.within_reach}}}};
}

}  // namespace firetrack::campaign
