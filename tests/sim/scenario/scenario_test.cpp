// Scenario loading: a scenario reads back exactly as written, absent keys
// take the header's defaults, the example scenarios all load, and every
// kind of mistake gives an error line naming the file, the line and the key.

#include "firetrack/sim/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firetrack/config/config_error.hpp"

namespace {

using firetrack::config::ConfigError;
using firetrack::sim::DistractorKind;
using firetrack::sim::FaultKind;
using firetrack::sim::load_scenario;
using firetrack::sim::parse_scenario;
using firetrack::sim::Scenario;
using testing::HasSubstr;

// Every key, none at its default; line numbers in the tests refer to it.
const std::string kFull = R"(duration_s = 300.0
seed = 42

[robot]
height_m = 20.0
link_m = 0.5
theta1_zero_error_deg = -0.3
theta2_zero_error_deg = 1.0
max_speed_dps = 45.0
max_acceleration_dps2 = 90.0
encoder_resolution_deg = 0.01

[camera]
width = 1280
height = 720
fps = 30.0
hfov_deg = 70.0
noise_sigma = 3.5
mount_error_deg = [0.1, 0.5, -0.5]
latency_ms = 50.0
distortion = [-0.1, 0.01, 0.001, -0.002, 0.0005]

[water]
pressure_mpa = 1.2
pressure_drift = 0.1
pressure_drift_period_s = 30.0
wind_mps = [2.0, -1.5]
nozzle_diameter_mm = 38.0
nozzle_velocity_coefficient = 0.95
breakup_coefficient = 6.0
droplet_median_mm = 2.5
droplet_spread = 2.5
droplet_classes = 7
spray_air_coupling = 0.8
spray_air_decay_m = 30.0
spray_cone_deg = 2.0
drag_scale = 1.3
misalignment_deg = [0.4, -0.3]
turbulence_m = 0.8
turbulence_band_hz = [0.5, 2.5]

[alarm]
at_s = 1.5
clear_s = 250.0

[[fire]]
x_m = 35.0
y_m = -12.5
diameter_m = 1.5
start_s = 10.0
flame_height_m = 2.0
extinguish_dose_s = 8.0
reignite_after_s = 20.0

[[fire]]
x_m = -5
y_m = 7

[[distractor]]
kind = "car"
x_m = 12.0
y_m = 3.0
size_m = 4.5

[[fault]]
kind = "axis_comm_loss"
at_s = 40.0
duration_s = 5.0
axis = 2

[wind]
gust_mps = 1.2
gust_time_s = 8.0
direction_swing_deg = 25.0
direction_time_s = 120.0

[supply]
pump_run_up_s = 3.0
pressure_sag = 0.2
pulsation = 0.03
pulsation_hz = 2.0
valve_stroke_s = 2.5
flow_switch_delay_s = 0.8
flow_switch_threshold = 0.4
standing_pressure = 0.25
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The ConfigError that parsing `text` throws, or a failure.
ConfigError error_of(const std::string& text) {
  try {
    parse_scenario(text, "s.toml");
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ConfigError({});
}

std::string message_of(const std::string& text) { return error_of(text).what(); }

std::filesystem::path scenarios_dir() {
  return std::filesystem::path(FIRETRACK_SOURCE_DIR) / "scenarios";
}

TEST(ScenarioLoading, FullScenarioParsesIntoExactlyTheValuesWritten) {
  const Scenario s = parse_scenario(kFull, "s.toml");
  EXPECT_EQ(s.source, "s.toml");
  EXPECT_DOUBLE_EQ(s.duration_s, 300.0);
  EXPECT_EQ(s.seed, 42u);

  EXPECT_DOUBLE_EQ(s.robot.height_m, 20.0);
  EXPECT_DOUBLE_EQ(s.robot.link_m, 0.5);
  EXPECT_DOUBLE_EQ(s.robot.theta1_zero_error_deg, -0.3);
  EXPECT_DOUBLE_EQ(s.robot.theta2_zero_error_deg, 1.0);
  EXPECT_DOUBLE_EQ(s.robot.max_speed_dps, 45.0);
  EXPECT_DOUBLE_EQ(s.robot.max_acceleration_dps2, 90.0);
  EXPECT_DOUBLE_EQ(s.robot.encoder_resolution_deg, 0.01);

  EXPECT_EQ(s.camera.width, 1280);
  EXPECT_EQ(s.camera.height, 720);
  EXPECT_DOUBLE_EQ(s.camera.fps, 30.0);
  EXPECT_DOUBLE_EQ(s.camera.hfov_deg, 70.0);
  EXPECT_DOUBLE_EQ(s.camera.noise_sigma, 3.5);
  EXPECT_EQ(s.camera.mount_error_deg, (std::array<double, 3>{0.1, 0.5, -0.5}));
  EXPECT_DOUBLE_EQ(s.camera.latency_ms, 50.0);
  EXPECT_EQ(s.camera.distortion, (std::array<double, 5>{-0.1, 0.01, 0.001, -0.002, 0.0005}));

  EXPECT_DOUBLE_EQ(s.water.pressure_mpa, 1.2);
  EXPECT_DOUBLE_EQ(s.water.pressure_drift, 0.1);
  EXPECT_DOUBLE_EQ(s.water.pressure_drift_period_s, 30.0);
  EXPECT_EQ(s.water.wind_mps, (std::array<double, 2>{2.0, -1.5}));
  EXPECT_DOUBLE_EQ(s.water.nozzle_diameter_mm, 38.0);
  EXPECT_DOUBLE_EQ(s.water.nozzle_velocity_coefficient, 0.95);
  EXPECT_DOUBLE_EQ(s.water.breakup_coefficient, 6.0);
  EXPECT_DOUBLE_EQ(s.water.droplet_median_mm, 2.5);
  EXPECT_DOUBLE_EQ(s.water.droplet_spread, 2.5);
  EXPECT_EQ(s.water.droplet_classes, 7);
  EXPECT_DOUBLE_EQ(s.water.spray_air_coupling, 0.8);
  EXPECT_DOUBLE_EQ(s.water.spray_air_decay_m, 30.0);
  EXPECT_DOUBLE_EQ(s.water.spray_cone_deg, 2.0);
  EXPECT_DOUBLE_EQ(s.water.drag_scale, 1.3);
  EXPECT_EQ(s.water.misalignment_deg, (std::array<double, 2>{0.4, -0.3}));
  EXPECT_DOUBLE_EQ(s.water.turbulence_m, 0.8);
  EXPECT_EQ(s.water.turbulence_band_hz, (std::array<double, 2>{0.5, 2.5}));

  // [water] wind_mps is the older name of [wind] mean_mps.
  EXPECT_EQ(s.wind.mean_mps, (std::array<double, 2>{2.0, -1.5}));
  EXPECT_DOUBLE_EQ(s.wind.gust_mps, 1.2);
  EXPECT_DOUBLE_EQ(s.wind.gust_time_s, 8.0);
  EXPECT_DOUBLE_EQ(s.wind.direction_swing_deg, 25.0);
  EXPECT_DOUBLE_EQ(s.wind.direction_time_s, 120.0);

  EXPECT_DOUBLE_EQ(s.supply.pump_run_up_s, 3.0);
  EXPECT_DOUBLE_EQ(s.supply.pressure_sag, 0.2);
  EXPECT_DOUBLE_EQ(s.supply.pulsation, 0.03);
  EXPECT_DOUBLE_EQ(s.supply.pulsation_hz, 2.0);
  EXPECT_DOUBLE_EQ(s.supply.valve_stroke_s, 2.5);
  EXPECT_DOUBLE_EQ(s.supply.flow_switch_delay_s, 0.8);
  EXPECT_DOUBLE_EQ(s.supply.flow_switch_threshold, 0.4);
  EXPECT_DOUBLE_EQ(s.supply.standing_pressure, 0.25);

  ASSERT_EQ(s.alarms.size(), 1u);
  EXPECT_EQ(s.alarms[0].at_s, 1.5);
  EXPECT_EQ(s.alarms[0].clear_s, 250.0);

  ASSERT_EQ(s.fires.size(), 2u);
  EXPECT_DOUBLE_EQ(s.fires[0].x_m, 35.0);
  EXPECT_DOUBLE_EQ(s.fires[0].y_m, -12.5);
  EXPECT_DOUBLE_EQ(s.fires[0].diameter_m, 1.5);
  EXPECT_DOUBLE_EQ(s.fires[0].start_s, 10.0);
  EXPECT_DOUBLE_EQ(s.fires[0].flame_height_m, 2.0);
  EXPECT_EQ(s.fires[0].extinguish_dose_s, 8.0);
  EXPECT_EQ(s.fires[0].reignite_after_s, 20.0);
  // Integers are accepted for real numbers.
  EXPECT_DOUBLE_EQ(s.fires[1].x_m, -5.0);
  EXPECT_DOUBLE_EQ(s.fires[1].y_m, 7.0);

  ASSERT_EQ(s.distractors.size(), 1u);
  EXPECT_EQ(s.distractors[0].kind, DistractorKind::car);
  EXPECT_DOUBLE_EQ(s.distractors[0].x_m, 12.0);
  EXPECT_DOUBLE_EQ(s.distractors[0].y_m, 3.0);
  EXPECT_DOUBLE_EQ(s.distractors[0].size_m, 4.5);

  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].kind, FaultKind::axis_comm_loss);
  EXPECT_DOUBLE_EQ(s.faults[0].at_s, 40.0);
  EXPECT_EQ(s.faults[0].duration_s, 5.0);
  EXPECT_EQ(s.faults[0].axis, 2);
}

// The fire's suppression, growth and re-heating keys, none at its default
// (kFull gives the deprecated extinguish_dose_s instead of the dose).
TEST(ScenarioLoading, TheFiresSuppressionAndGrowthKeysParseIntoTheValuesWritten) {
  const Scenario s = parse_scenario(
      "[[fire]]\nx_m = 1\ny_m = 2\ndiameter_m = 2.0\nrequired_rate_lpm_per_m2 = 4.5\n"
      "dose_l_per_m2 = 25.0\ngrowth_mps = 0.01\nmax_diameter_m = 6.0\nreheat_s = 45.0\n",
      "s.toml");
  ASSERT_EQ(s.fires.size(), 1u);
  EXPECT_DOUBLE_EQ(s.fires[0].required_rate_lpm_per_m2, 4.5);
  EXPECT_DOUBLE_EQ(s.fires[0].dose_l_per_m2, 25.0);
  EXPECT_FALSE(s.fires[0].extinguish_dose_s.has_value());
  EXPECT_DOUBLE_EQ(s.fires[0].growth_mps, 0.01);
  EXPECT_EQ(s.fires[0].max_diameter_m, 6.0);
  EXPECT_DOUBLE_EQ(s.fires[0].reheat_s, 45.0);
}

// The drives' keys, none at its default.
TEST(ScenarioLoading, TheDrivesKeysParseIntoTheValuesWritten) {
  const Scenario s = parse_scenario(
      "[robot]\nposition_bandwidth_hz = 12.0\nbacklash_deg = 0.05\n"
      "drive_stiffness_nm_per_deg = 400.0\njoint1_reaction_torque_nm_per_mpa = -3.0\n"
      "joint2_reaction_torque_nm_per_mpa = 75.0\nencoder_noise_deg = 0.004\n",
      "s.toml");
  EXPECT_DOUBLE_EQ(s.robot.position_bandwidth_hz, 12.0);
  EXPECT_DOUBLE_EQ(s.robot.backlash_deg, 0.05);
  EXPECT_DOUBLE_EQ(s.robot.drive_stiffness_nm_per_deg, 400.0);
  EXPECT_DOUBLE_EQ(s.robot.joint1_reaction_torque_nm_per_mpa, -3.0);
  EXPECT_DOUBLE_EQ(s.robot.joint2_reaction_torque_nm_per_mpa, 75.0);
  EXPECT_DOUBLE_EQ(s.robot.encoder_noise_deg, 0.004);
}

TEST(ScenarioLoading, TheCamerasClockKeysParseIntoTheValuesWritten) {
  const Scenario s = parse_scenario(
      "[camera]\ntimestamp_offset_ms = -12.5\ntimestamp_jitter_ms = 30.0\n", "s.toml");
  EXPECT_DOUBLE_EQ(s.camera.timestamp_offset_ms, -12.5);
  EXPECT_DOUBLE_EQ(s.camera.timestamp_jitter_ms, 30.0);
  EXPECT_THAT(message_of("[camera]\ntimestamp_jitter_ms = 41.0\n"),
              HasSubstr("s.toml:2: camera.timestamp_jitter_ms: must be at least 0 and at most 40"));
}

TEST(ScenarioLoading, TheLostFramesAndTheWetGroundKeysParseAndAreChecked) {
  const Scenario s = parse_scenario(
      "[camera]\ndrop_probability = 0.1\ndrop_burst_frames = 3\n"
      "[ground]\nwater_held_mm = 2.5\ndrying_mm_per_h = 0\n",
      "s.toml");
  EXPECT_DOUBLE_EQ(s.camera.drop_probability, 0.1);
  EXPECT_DOUBLE_EQ(s.camera.drop_burst_frames, 3.0);
  EXPECT_DOUBLE_EQ(s.ground.water_held_mm, 2.5);
  EXPECT_DOUBLE_EQ(s.ground.drying_mm_per_h, 0.0);
  // Off by default: no frame lost; a surface that keeps 1 mm, drying at 0.5 mm/h.
  const Scenario defaults = parse_scenario("", "s.toml");
  EXPECT_DOUBLE_EQ(defaults.camera.drop_probability, 0.0);
  EXPECT_DOUBLE_EQ(defaults.ground.water_held_mm, 1.0);
  EXPECT_DOUBLE_EQ(defaults.ground.drying_mm_per_h, 0.5);
  const std::string errors = message_of(
      "[camera]\ndrop_probability = 1.5\ndrop_burst_frames = 0.5\n"
      "[ground]\nwater_held_mm = 0\ndrying_mm_per_h = -1\nwetness = 1\n");
  EXPECT_THAT(errors,
              HasSubstr("s.toml:2: camera.drop_probability: must be at least 0 and at most 0.9"));
  EXPECT_THAT(errors,
              HasSubstr("s.toml:3: camera.drop_burst_frames: must be at least 1 and at most 100"));
  EXPECT_THAT(errors,
              HasSubstr("s.toml:5: ground.water_held_mm: must be at least 0.01 and at most 50"));
  EXPECT_THAT(errors,
              HasSubstr("s.toml:6: ground.drying_mm_per_h: must be at least 0 and at most 100"));
  EXPECT_THAT(errors, HasSubstr("s.toml:7: ground.wetness: unknown key"));
}

TEST(ScenarioLoading, AFireTakesTheDoseOrTheDeprecatedSecondsNotBoth) {
  EXPECT_THAT(message_of("[[fire]]\nx_m = 1\ny_m = 2\ndose_l_per_m2 = 25.0\n"
                         "extinguish_dose_s = 6.0\n"),
              HasSubstr("s.toml:5: fire[0].extinguish_dose_s: give dose_l_per_m2 or the "
                        "deprecated extinguish_dose_s, not both"));
  EXPECT_THAT(message_of("[[fire]]\nx_m = 1\ny_m = 2\ndiameter_m = 3.0\nmax_diameter_m = 2.0\n"),
              HasSubstr("s.toml:5: fire[0].max_diameter_m: must be at least diameter_m"));
}

TEST(ScenarioLoading, AbsentSectionsAndKeysTakeTheHeadersDefaults) {
  const Scenario defaults;
  const Scenario s = parse_scenario("", "empty.toml");
  EXPECT_EQ(s.duration_s, defaults.duration_s);
  EXPECT_EQ(s.seed, defaults.seed);
  EXPECT_EQ(s.robot.height_m, defaults.robot.height_m);
  EXPECT_EQ(s.robot.link_m, defaults.robot.link_m);
  EXPECT_EQ(s.robot.theta1_zero_error_deg, defaults.robot.theta1_zero_error_deg);
  EXPECT_EQ(s.robot.theta2_zero_error_deg, defaults.robot.theta2_zero_error_deg);
  EXPECT_EQ(s.robot.max_speed_dps, defaults.robot.max_speed_dps);
  EXPECT_EQ(s.robot.max_acceleration_dps2, defaults.robot.max_acceleration_dps2);
  EXPECT_EQ(s.robot.encoder_resolution_deg, defaults.robot.encoder_resolution_deg);
  EXPECT_EQ(s.robot.position_bandwidth_hz, defaults.robot.position_bandwidth_hz);
  EXPECT_EQ(s.robot.backlash_deg, defaults.robot.backlash_deg);
  EXPECT_EQ(s.robot.drive_stiffness_nm_per_deg, defaults.robot.drive_stiffness_nm_per_deg);
  EXPECT_EQ(s.robot.joint1_reaction_torque_nm_per_mpa,
            defaults.robot.joint1_reaction_torque_nm_per_mpa);
  EXPECT_EQ(s.robot.joint2_reaction_torque_nm_per_mpa,
            defaults.robot.joint2_reaction_torque_nm_per_mpa);
  EXPECT_EQ(s.robot.encoder_noise_deg, defaults.robot.encoder_noise_deg);
  EXPECT_EQ(s.camera.width, defaults.camera.width);
  EXPECT_EQ(s.camera.height, defaults.camera.height);
  EXPECT_EQ(s.camera.fps, defaults.camera.fps);
  EXPECT_EQ(s.camera.hfov_deg, defaults.camera.hfov_deg);
  EXPECT_EQ(s.camera.noise_sigma, defaults.camera.noise_sigma);
  EXPECT_EQ(s.camera.mount_error_deg, defaults.camera.mount_error_deg);
  EXPECT_EQ(s.camera.latency_ms, defaults.camera.latency_ms);
  EXPECT_EQ(s.camera.distortion, defaults.camera.distortion);
  EXPECT_EQ(s.camera.timestamp_offset_ms, defaults.camera.timestamp_offset_ms);
  EXPECT_EQ(s.camera.timestamp_jitter_ms, defaults.camera.timestamp_jitter_ms);
  EXPECT_EQ(s.water.pressure_mpa, defaults.water.pressure_mpa);
  EXPECT_EQ(s.water.pressure_drift, defaults.water.pressure_drift);
  EXPECT_EQ(s.water.pressure_drift_period_s, defaults.water.pressure_drift_period_s);
  EXPECT_EQ(s.water.wind_mps, defaults.water.wind_mps);
  EXPECT_EQ(s.water.nozzle_diameter_mm, defaults.water.nozzle_diameter_mm);
  EXPECT_EQ(s.water.nozzle_velocity_coefficient, defaults.water.nozzle_velocity_coefficient);
  EXPECT_EQ(s.water.breakup_coefficient, defaults.water.breakup_coefficient);
  EXPECT_EQ(s.water.droplet_median_mm, defaults.water.droplet_median_mm);
  EXPECT_EQ(s.water.droplet_spread, defaults.water.droplet_spread);
  EXPECT_EQ(s.water.droplet_classes, defaults.water.droplet_classes);
  EXPECT_EQ(s.water.spray_air_coupling, defaults.water.spray_air_coupling);
  EXPECT_EQ(s.water.spray_air_decay_m, defaults.water.spray_air_decay_m);
  EXPECT_EQ(s.water.spray_cone_deg, defaults.water.spray_cone_deg);
  EXPECT_EQ(s.water.drag_scale, defaults.water.drag_scale);
  EXPECT_EQ(s.water.misalignment_deg, defaults.water.misalignment_deg);
  EXPECT_EQ(s.water.turbulence_m, defaults.water.turbulence_m);
  EXPECT_EQ(s.water.turbulence_band_hz, defaults.water.turbulence_band_hz);
  EXPECT_EQ(s.wind.mean_mps, defaults.wind.mean_mps);
  EXPECT_EQ(s.wind.gust_mps, defaults.wind.gust_mps);
  EXPECT_EQ(s.wind.gust_time_s, defaults.wind.gust_time_s);
  EXPECT_EQ(s.wind.direction_swing_deg, defaults.wind.direction_swing_deg);
  EXPECT_EQ(s.wind.direction_time_s, defaults.wind.direction_time_s);
  EXPECT_EQ(s.supply.pump_run_up_s, defaults.supply.pump_run_up_s);
  EXPECT_EQ(s.supply.pressure_sag, defaults.supply.pressure_sag);
  EXPECT_EQ(s.supply.pulsation, defaults.supply.pulsation);
  EXPECT_EQ(s.supply.pulsation_hz, defaults.supply.pulsation_hz);
  EXPECT_EQ(s.supply.valve_stroke_s, defaults.supply.valve_stroke_s);
  EXPECT_EQ(s.supply.flow_switch_delay_s, defaults.supply.flow_switch_delay_s);
  EXPECT_EQ(s.supply.flow_switch_threshold, defaults.supply.flow_switch_threshold);
  EXPECT_EQ(s.supply.standing_pressure, 0.0);
  EXPECT_TRUE(s.alarms.empty());
  EXPECT_TRUE(s.fires.empty());
  EXPECT_TRUE(s.distractors.empty());
  EXPECT_TRUE(s.faults.empty());
  // The values the docs promise, so that a changed default is noticed.
  EXPECT_EQ(s.duration_s, 120.0);
  EXPECT_EQ(s.robot.height_m, 25.0);
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_EQ(s.camera.height, 360);
}

TEST(ScenarioLoading, EntriesGivenOnlyTheirRequiredKeysTakeDefaults) {
  const Scenario s = parse_scenario(
      "[alarm]\nat_s = 2\n[[fire]]\nx_m = 1\ny_m = 2\n"
      "[[distractor]]\nkind = \"puddle\"\nx_m = 3\ny_m = 4\n"
      "[[fault]]\nkind = \"estop\"\nat_s = 5\n",
      "s.toml");
  const firetrack::sim::ScenarioFire fire_defaults;
  const firetrack::sim::ScenarioDistractor distractor_defaults;
  const firetrack::sim::ScenarioFault fault_defaults;
  ASSERT_EQ(s.alarms.size(), 1u);
  EXPECT_EQ(s.alarms[0].at_s, 2.0);
  EXPECT_FALSE(s.alarms[0].clear_s.has_value());
  ASSERT_EQ(s.fires.size(), 1u);
  EXPECT_EQ(s.fires[0].diameter_m, fire_defaults.diameter_m);
  EXPECT_EQ(s.fires[0].start_s, fire_defaults.start_s);
  EXPECT_EQ(s.fires[0].flame_height_m, fire_defaults.flame_height_m);
  EXPECT_EQ(s.fires[0].required_rate_lpm_per_m2, fire_defaults.required_rate_lpm_per_m2);
  EXPECT_EQ(s.fires[0].dose_l_per_m2, fire_defaults.dose_l_per_m2);
  EXPECT_FALSE(s.fires[0].extinguish_dose_s.has_value());
  EXPECT_EQ(s.fires[0].growth_mps, fire_defaults.growth_mps);
  EXPECT_FALSE(s.fires[0].max_diameter_m.has_value());
  EXPECT_EQ(s.fires[0].reheat_s, fire_defaults.reheat_s);
  EXPECT_FALSE(s.fires[0].reignite_after_s.has_value());
  ASSERT_EQ(s.distractors.size(), 1u);
  EXPECT_EQ(s.distractors[0].kind, DistractorKind::puddle);
  EXPECT_EQ(s.distractors[0].size_m, distractor_defaults.size_m);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].kind, FaultKind::estop);
  EXPECT_EQ(s.faults[0].at_s, 5.0);
  EXPECT_FALSE(s.faults[0].duration_s.has_value());
  EXPECT_EQ(s.faults[0].axis, fault_defaults.axis);
}

TEST(ScenarioLoading, EveryDistractorKindNameParses) {
  const std::vector<std::pair<DistractorKind, std::string>> kinds{
      {DistractorKind::sun_glare, "sun_glare"},
      {DistractorKind::white_shirt, "white_shirt"},
      {DistractorKind::car, "car"},
      {DistractorKind::puddle, "puddle"},
      {DistractorKind::hot_object, "hot_object"}};
  for (const auto& [kind, text] : kinds) {
    EXPECT_EQ(firetrack::sim::name(kind), text);
    const Scenario s =
        parse_scenario("[[distractor]]\nkind = \"" + text + "\"\nx_m = 1.0\ny_m = 2.0\n", "s.toml");
    ASSERT_EQ(s.distractors.size(), 1u);
    EXPECT_EQ(s.distractors[0].kind, kind) << text;
  }
}

TEST(ScenarioLoading, EveryFaultKindNameParses) {
  const std::vector<std::pair<FaultKind, std::string>> kinds{
      {FaultKind::camera_stall, "camera_stall"},
      {FaultKind::axis_comm_loss, "axis_comm_loss"},
      {FaultKind::filter_stuck, "filter_stuck"},
      {FaultKind::flow_lost, "flow_lost"},
      {FaultKind::estop, "estop"},
      {FaultKind::axis_fault, "axis_fault"},
      {FaultKind::camera_failed, "camera_failed"},
      {FaultKind::output_failed, "output_failed"},
      {FaultKind::frames_corrupted, "frames_corrupted"},
      {FaultKind::alarm_chatter, "alarm_chatter"},
      {FaultKind::valve_stuck, "valve_stuck"},
      {FaultKind::valve_stuck_energised, "valve_stuck_energised"}};
  for (const auto& [kind, text] : kinds) {
    EXPECT_EQ(firetrack::sim::name(kind), text);
    const Scenario s = parse_scenario("[[fault]]\nkind = \"" + text + "\"\nat_s = 3.0\n", "s.toml");
    ASSERT_EQ(s.faults.size(), 1u);
    EXPECT_EQ(s.faults[0].kind, kind) << text;
  }
}

TEST(ScenarioErrors, UnknownTopLevelKeyNamesFileLineAndKey) {
  EXPECT_THAT(message_of(replaced(kFull, "seed = 42", "seed = 42\nduration = 10")),
              HasSubstr("s.toml:3: duration: unknown key"));
}

TEST(ScenarioErrors, UnknownTableIsReported) {
  EXPECT_THAT(message_of(kFull + "\n[weather]\nx = 3\n"),
              HasSubstr("s.toml:87: weather: unknown table"));
}

TEST(ScenarioErrors, UnknownKeyInATableNamesTheDottedKey) {
  EXPECT_THAT(message_of(replaced(kFull, "link_m = 0.5", "link_m = 0.5\nlink_mm = 500")),
              HasSubstr("s.toml:7: robot.link_mm: unknown key"));
}

TEST(ScenarioErrors, UnknownKeyInAFireEntryNamesTheEntry) {
  EXPECT_THAT(message_of(replaced(kFull, "y_m = 7", "y_m = 7\ncolour = \"red\"")),
              HasSubstr("s.toml:58: fire[1].colour: unknown key"));
}

TEST(ScenarioErrors, UnknownKeyInAFaultEntryIsReported) {
  EXPECT_THAT(message_of(replaced(kFull, "axis = 2", "axis = 2\njoint = 2")),
              HasSubstr("s.toml:70: fault[0].joint: unknown key"));
}

TEST(ScenarioErrors, WrongTypeIsReported) {
  EXPECT_THAT(message_of(replaced(kFull, "height_m = 20.0", "height_m = \"20\"")),
              HasSubstr("s.toml:5: robot.height_m: must be a number, not a string"));
  EXPECT_THAT(message_of(replaced(kFull, "width = 1280", "width = 1280.5")),
              HasSubstr("s.toml:14: camera.width: must be a whole number, not a number"));
  EXPECT_THAT(message_of(replaced(kFull, "[2.0, -1.5]", "[2.0, \"east\"]")),
              HasSubstr("s.toml:27: water.wind_mps: element 2 must be a number, not a string"));
  EXPECT_THAT(message_of(replaced(kFull, "[robot]", "[[robot]]")),
              HasSubstr("robot: must be a table, not an array"));
}

TEST(ScenarioErrors, SingleFireTableInsteadOfArrayIsReported) {
  EXPECT_THAT(message_of("[fire]\nx_m = 1\ny_m = 2\n"),
              HasSubstr("s.toml:1: fire: must be an array of tables ([[fire]])"));
}

TEST(ScenarioErrors, OutOfRangeValueSaysTheRangeAndTheValue) {
  // Kilopascals for megapascals.
  EXPECT_THAT(message_of(replaced(kFull, "pressure_mpa = 1.2", "pressure_mpa = 800")),
              HasSubstr("s.toml:24: water.pressure_mpa: must be at least 0.05 and at most 5 "
                        "(got 800)"));
  EXPECT_THAT(message_of(replaced(kFull, "duration_s = 300.0", "duration_s = 0")),
              HasSubstr("s.toml:1: duration_s: must be greater than 0 and at most 604800 (got 0)"));
  EXPECT_THAT(message_of(replaced(kFull, "seed = 42", "seed = -1")),
              HasSubstr("s.toml:2: seed: must be at least 0"));
  EXPECT_THAT(message_of(replaced(kFull, "x_m = 35.0", "x_m = 35000.0")),
              HasSubstr("s.toml:47: fire[0].x_m: must be at least -500 and at most 500"));
  EXPECT_THAT(message_of(replaced(kFull, "[0.1, 0.5, -0.5]", "[0.1, 28.6, -0.5]")),
              HasSubstr("s.toml:19: camera.mount_error_deg: element 2 must be at least -10"));
  EXPECT_THAT(message_of(replaced(kFull, "axis = 2", "axis = 3")),
              HasSubstr("s.toml:69: fault[0].axis: must be at least 1 and at most 2 (got 3)"));
}

TEST(ScenarioErrors, ArrayOfTheWrongLengthIsReported) {
  EXPECT_THAT(message_of(replaced(kFull, "[0.1, 0.5, -0.5]", "[0.5, -0.5]")),
              HasSubstr("s.toml:19: camera.mount_error_deg: must have exactly 3 numbers (got 2)"));
}

TEST(ScenarioErrors, MissingRequiredFireKeyPointsAtTheEntry) {
  EXPECT_THAT(message_of(replaced(kFull, "y_m = 7\n", "")),
              HasSubstr("s.toml:55: fire[1].y_m: required key is missing"));
}

TEST(ScenarioErrors, MissingDistractorKindAndFaultTimeAreReported) {
  std::string text = replaced(kFull, "kind = \"car\"\n", "");
  text = replaced(text, "at_s = 40.0\n", "");
  const ConfigError error = error_of(text);
  ASSERT_EQ(error.issues().size(), 2u) << error.what();
  EXPECT_EQ(error.issues()[0].to_string(),
            "s.toml:59: distractor[0].kind: required key is missing");
  EXPECT_EQ(error.issues()[1].to_string(), "s.toml:64: fault[0].at_s: required key is missing");
}

// The IR band's distractors and a fire's residue: their keys read, kept by
// the writer, and refused where they do not apply or out of range.
TEST(ScenarioFlames, ExhaustGlintAndResidueKeysAreReadWrittenAndChecked) {
  const std::string text = R"(
[[fire]]
x_m = 10.0
y_m = 5.0
residue_glow = 0.4
residue_cooling_s = 30.0

[[distractor]]
kind = "exhaust"
x_m = 3.0
y_m = 4.0
temperature_c = 700.0
height_m = 1.2
direction_deg = 45.0

[[distractor]]
kind = "water_glint"
x_m = 6.0
y_m = 7.0
glint_level = 0.5
ripple_hz = 8.0
)";
  const Scenario scenario = parse_scenario(text, "s.toml");
  ASSERT_EQ(scenario.fires.size(), 1u);
  EXPECT_EQ(scenario.fires[0].residue_glow, 0.4);
  EXPECT_EQ(scenario.fires[0].residue_cooling_s, 30.0);
  ASSERT_EQ(scenario.distractors.size(), 2u);
  EXPECT_EQ(scenario.distractors[0].kind, DistractorKind::exhaust);
  EXPECT_EQ(scenario.distractors[0].temperature_c, 700.0);
  EXPECT_EQ(scenario.distractors[0].height_m, 1.2);
  EXPECT_EQ(scenario.distractors[0].direction_deg, 45.0);
  EXPECT_EQ(scenario.distractors[1].kind, DistractorKind::water_glint);
  EXPECT_EQ(scenario.distractors[1].glint_level, 0.5);
  EXPECT_EQ(scenario.distractors[1].ripple_hz, 8.0);
  const Scenario again = parse_scenario(scenario_toml(scenario), "again.toml");
  EXPECT_EQ(again.fires[0].residue_glow, 0.4);
  EXPECT_EQ(again.distractors[0].temperature_c, 700.0);
  EXPECT_EQ(again.distractors[1].ripple_hz, 8.0);
  // A glint has no temperature; a glow above the flames' own is refused.
  EXPECT_THROW(parse_scenario("[[distractor]]\nkind = \"water_glint\"\nx_m = 1.0\ny_m = 1.0\n"
                              "temperature_c = 300.0\n",
                              "s.toml"),
               ConfigError);
  EXPECT_THROW(parse_scenario("[[fire]]\nx_m = 1.0\ny_m = 1.0\nresidue_glow = 1.5\n", "s.toml"),
               ConfigError);
}

TEST(ScenarioErrors, BadKindListsTheAllowedValues) {
  EXPECT_THAT(message_of(replaced(kFull, "kind = \"car\"", "kind = \"truck\"")),
              HasSubstr("s.toml:60: distractor[0].kind: must be one of \"sun_glare\", "
                        "\"white_shirt\", \"car\", \"puddle\", \"hot_object\", \"exhaust\", "
                        "\"water_glint\" (got \"truck\")"));
  EXPECT_THAT(message_of(replaced(kFull, "kind = \"axis_comm_loss\"", "kind = \"power_cut\"")),
              HasSubstr("s.toml:66: fault[0].kind: must be one of \"camera_stall\", "
                        "\"axis_comm_loss\", \"filter_stuck\", \"flow_lost\", \"estop\", "
                        "\"axis_fault\", \"camera_failed\", \"output_failed\", "
                        "\"frames_corrupted\", \"alarm_chatter\", \"valve_stuck\", "
                        "\"valve_stuck_energised\" (got \"power_cut\")"));
}

TEST(ScenarioErrors, AlarmClearedBeforeItIsRaisedIsRefused) {
  EXPECT_THAT(message_of(replaced(kFull, "clear_s = 250.0", "clear_s = 1.0")),
              HasSubstr("s.toml:44: alarm.clear_s: must be later than at_s"));
  EXPECT_THAT(message_of(replaced(kFull, "clear_s = 250.0", "clear_s = 1.5")),
              HasSubstr("s.toml:44: alarm.clear_s: must be later than at_s"));
}

// A site's day: the panel raised and reset several times ([[alarm]]).
TEST(ScenarioLoading, SeveralAlarmsAreReadInTheirOrder) {
  const Scenario s = parse_scenario(
      "duration_s = 7200\n"
      "[[alarm]]\nat_s = 10\nclear_s = 600\n"
      "[[alarm]]\nat_s = 3600\nclear_s = 4200\n"
      "[[alarm]]\nat_s = 7000\n",
      "s.toml");
  ASSERT_EQ(s.alarms.size(), 3u);
  EXPECT_EQ(s.alarms[0].at_s, 10.0);
  EXPECT_EQ(s.alarms[0].clear_s, 600.0);
  EXPECT_EQ(s.alarms[1].at_s, 3600.0);
  EXPECT_EQ(s.alarms[1].clear_s, 4200.0);
  EXPECT_EQ(s.alarms[2].at_s, 7000.0);
  EXPECT_FALSE(s.alarms[2].clear_s.has_value());
}

TEST(ScenarioErrors, AnAlarmRaisedBeforeTheOneBeforeItClearedIsRefused) {
  EXPECT_THAT(message_of("duration_s = 900\n"
                         "[[alarm]]\nat_s = 10\nclear_s = 600\n"
                         "[[alarm]]\nat_s = 500\n"),
              HasSubstr("s.toml:6: alarm[1].at_s: must be later than the clear_s of the alarm "
                        "before it (600 s)"));
  EXPECT_THAT(message_of("duration_s = 900\n"
                         "[[alarm]]\nat_s = 10\n"
                         "[[alarm]]\nat_s = 500\n"),
              HasSubstr("s.toml:5: alarm[1].at_s: the alarm before it is never cleared"));
  EXPECT_THAT(message_of("alarm = 5\n"),
              HasSubstr("s.toml:1: alarm: must be a table ([alarm]) or an array of tables"));
}

TEST(ScenarioErrors, AlarmClearedWithoutBeingRaisedIsRefused) {
  EXPECT_THAT(message_of(replaced(kFull, "at_s = 1.5\n", "")),
              HasSubstr("s.toml:43: alarm.clear_s: needs at_s"));
}

TEST(ScenarioErrors, EventsAfterTheEndAreRefused) {
  EXPECT_THAT(message_of(replaced(kFull, "at_s = 40.0", "at_s = 400.0")),
              HasSubstr("s.toml:67: fault[0].at_s: must not be later than duration_s (300 s)"));
  EXPECT_THAT(message_of(replaced(kFull, "clear_s = 250.0", "clear_s = 301")),
              HasSubstr("s.toml:44: alarm.clear_s: must not be later than duration_s"));
  EXPECT_THAT(message_of(replaced(kFull, "start_s = 10.0", "start_s = 310.0")),
              HasSubstr("s.toml:50: fire[0].start_s: must not be later than duration_s"));
}

TEST(ScenarioErrors, AWrongDurationIsReportedOnceWithoutEchoes) {
  // 300 s written as microseconds: the fault at 40 s is not blamed for it.
  const ConfigError error = error_of(replaced(kFull, "duration_s = 300.0", "duration_s = 3000000"));
  ASSERT_EQ(error.issues().size(), 1u) << error.what();
  EXPECT_EQ(error.issues()[0].key, "duration_s");
}

TEST(ScenarioErrors, OddImageSidesAreRefused) {
  std::string text = replaced(kFull, "width = 1280", "width = 1279");
  text = replaced(text, "height = 720", "height = 721");
  const std::string message = message_of(text);
  EXPECT_THAT(message, HasSubstr("s.toml:14: camera.width: must be even"));
  EXPECT_THAT(message, HasSubstr("s.toml:15: camera.height: must be even"));
}

TEST(ScenarioErrors, AxisOnAnotherFaultKindIsRefused) {
  EXPECT_THAT(message_of(replaced(kFull, "kind = \"axis_comm_loss\"", "kind = \"flow_lost\"")),
              HasSubstr("s.toml:69: fault[0].axis: only applies to kind = \"axis_comm_loss\" or "
                        "\"axis_fault\""));
}

TEST(ScenarioErrors, AToggleTimeIsGivenOnlyForAlarmChatter) {
  const firetrack::sim::Scenario scenario = parse_scenario(
      replaced(kFull, "kind = \"axis_comm_loss\"\nat_s = 40.0\nduration_s = 5.0\naxis = 2",
               "kind = \"alarm_chatter\"\nat_s = 40.0\ntoggle_s = 0.03"),
      "s.toml");
  ASSERT_EQ(scenario.faults.size(), 1u);
  EXPECT_EQ(scenario.faults[0].toggle_s, 0.03);
  EXPECT_THAT(message_of(replaced(kFull, "axis = 2", "axis = 2\ntoggle_s = 0.05")),
              HasSubstr("fault[0].toggle_s: only applies to kind = \"alarm_chatter\""));
}

TEST(ScenarioErrors, AnOutputIsNamedOnlyOnAnOutputFault) {
  const firetrack::sim::Scenario scenario = parse_scenario(
      replaced(kFull, "kind = \"axis_comm_loss\"\nat_s = 40.0\nduration_s = 5.0\naxis = 2",
               "kind = \"output_failed\"\nat_s = 40.0\noutput = \"pump\""),
      "s.toml");
  ASSERT_EQ(scenario.faults.size(), 1u);
  EXPECT_EQ(scenario.faults[0].output, "pump");
  EXPECT_THAT(message_of(replaced(kFull, "axis = 2", "output = \"valve\"")),
              HasSubstr("fault[0].output: only applies to kind = \"output_failed\""));
  EXPECT_THAT(message_of(replaced(kFull,
                                  "kind = \"axis_comm_loss\"\nat_s = 40.0\nduration_s = "
                                  "5.0\naxis = 2",
                                  "kind = \"output_failed\"\nat_s = 40.0\noutput = \"siren\"")),
              HasSubstr("fault[0].output: must be one of \"valve\", \"pump\""));
}

TEST(ScenarioErrors, LinkLongerThanHeightIsRefused) {
  EXPECT_THAT(
      message_of(replaced(kFull, "height_m = 20.0\nlink_m = 0.5", "height_m = 1.0\nlink_m = 1.5")),
      HasSubstr("robot.link_m: must be shorter than height_m"));
}

TEST(ScenarioErrors, EveryProblemIsListedAtOnce) {
  std::string text = replaced(kFull, "fps = 30.0", "fps = 0");
  text = replaced(text, "size_m = 4.5", "size_m = \"big\"");
  text = replaced(text, "y_m = 7", "y_m = 7\nz_m = 0");
  const ConfigError error = error_of(text);
  ASSERT_EQ(error.issues().size(), 3u) << error.what();
  EXPECT_EQ(error.issues()[0].key, "camera.fps");
  EXPECT_EQ(error.issues()[1].key, "fire[1].z_m");
  EXPECT_EQ(error.issues()[2].key, "distractor[0].size_m");
}

TEST(ScenarioErrors, SyntaxErrorNamesTheLine) {
  EXPECT_THAT(message_of(replaced(kFull, "seed = 42", "seed = = 42")),
              HasSubstr("s.toml:2: syntax error"));
}

TEST(ScenarioErrors, MissingFileNamesTheFile) {
  try {
    load_scenario("/nonexistent/scenarios/fire.toml");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(),
                HasSubstr("/nonexistent/scenarios/fire.toml: the file does not exist"));
  }
}

TEST(ScenarioErrors, LoadedFileIsNamedInItsErrors) {
  const std::filesystem::path path =
      std::filesystem::path(FIRETRACK_BINARY_DIR) / "scenario_test_bad.toml";
  {
    std::ofstream file(path);
    file << "# bad on purpose\nduration_s = 60\n[camera]\nfsp = 25\n";
  }
  try {
    load_scenario(path);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path.string() + ":4: camera.fsp: unknown key"));
  }
  std::filesystem::remove(path);
}

// The example scenarios are what the hardware-in-the-loop tests and the demo
// run: each must load, and each must say in its first line what it is for.
std::vector<std::filesystem::path> example_scenarios() {
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(scenarios_dir())) {
    if (entry.path().extension() == ".toml") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(ScenarioFiles, EveryExampleScenarioLoadsWithoutIssues) {
  const std::vector<std::filesystem::path> paths = example_scenarios();
  EXPECT_GE(paths.size(), 18u);
  for (const std::filesystem::path& path : paths) {
    SCOPED_TRACE(path.string());
    EXPECT_NO_THROW({
      try {
        const Scenario scenario = load_scenario(path);
        EXPECT_EQ(scenario.source, path.string());
      } catch (const ConfigError& error) {
        ADD_FAILURE() << error.what();
        throw;
      }
    });
    std::ifstream file(path);
    std::string first_line;
    std::getline(file, first_line);
    EXPECT_THAT(first_line, testing::StartsWith("# "));
  }
}

TEST(ScenarioFiles, PaperScenariosAreThePapersLayout) {
  for (const int coordinate : {15, 25, 35, 45}) {
    const std::string file =
        "paper_" + std::to_string(coordinate) + "_" + std::to_string(coordinate) + ".toml";
    SCOPED_TRACE(file);
    const Scenario s = load_scenario(scenarios_dir() / file);
    EXPECT_EQ(s.robot.height_m, 25.0);
    EXPECT_EQ(s.duration_s, 120.0);
    ASSERT_EQ(s.alarms.size(), 1u);
    EXPECT_EQ(s.alarms[0].at_s, 1.0);
    EXPECT_EQ(s.camera.width, 640);
    EXPECT_EQ(s.camera.height, 360);
    ASSERT_EQ(s.fires.size(), 1u);
    EXPECT_EQ(s.fires[0].x_m, coordinate);
    EXPECT_EQ(s.fires[0].y_m, coordinate);
    EXPECT_EQ(s.fires[0].diameter_m, 0.5);
  }
}

TEST(ScenarioFiles, FaultScenariosStrikeWhileSpraying) {
  for (const FaultKind kind : {FaultKind::camera_stall, FaultKind::axis_comm_loss,
                               FaultKind::filter_stuck, FaultKind::flow_lost, FaultKind::estop}) {
    const std::string file = "fault_" + std::string(firetrack::sim::name(kind)) + ".toml";
    SCOPED_TRACE(file);
    const Scenario s = load_scenario(scenarios_dir() / file);
    ASSERT_EQ(s.fires.size(), 1u);
    EXPECT_EQ(s.fires[0].x_m, 25.0);
    EXPECT_EQ(s.fires[0].y_m, 25.0);
    ASSERT_EQ(s.faults.size(), 1u);
    EXPECT_EQ(s.faults[0].kind, kind);
    EXPECT_EQ(s.faults[0].at_s, 40.0);
  }
}

}  // namespace

namespace {

TEST(ScenarioLoading, TheWindIsReadFromItsOwnTable) {
  const Scenario s = parse_scenario("[wind]\nmean_mps = [3.0, -1.0]\n", "s.toml");
  EXPECT_EQ(s.wind.mean_mps, (std::array<double, 2>{3.0, -1.0}));
  EXPECT_FALSE(s.water.wind_mps.has_value());
}

TEST(ScenarioErrors, TheWindGivenTwiceIsRefused) {
  EXPECT_THAT(message_of("[water]\nwind_mps = [1.0, 0.0]\n[wind]\nmean_mps = [3.0, -1.0]\n"),
              HasSubstr("s.toml:4: wind.mean_mps: the wind is also given as [water] wind_mps"));
}

TEST(ScenarioErrors, TheRetiredDragKeySaysWhatReplacedIt) {
  EXPECT_THAT(message_of("[water]\ndrag_per_m = 0.02\n"),
              HasSubstr("s.toml:2: water.drag_per_m: retired: the world's jet has its own "
                        "physics; scale its drag with drag_scale"));
}

TEST(ScenarioErrors, AnUpsideDownTurbulenceBandIsRefused) {
  EXPECT_THAT(message_of("[water]\nturbulence_band_hz = [3.0, 1.0]\n"),
              HasSubstr("s.toml:2: water.turbulence_band_hz: the lowest frequency must not be "
                        "above the highest"));
}

}  // namespace

// The light over the site (issue 18.4): day unless given, each level by its
// name, anything else refused at its line with the names it takes.
TEST(ScenarioLight, DayUnlessGivenAndEachLevelByItsName) {
  EXPECT_EQ(parse_scenario("duration_s = 10\n", "s.toml").light, firetrack::sim::SceneLight::day);
  EXPECT_EQ(parse_scenario("light = \"dusk\"\n", "s.toml").light, firetrack::sim::SceneLight::dusk);
  EXPECT_EQ(parse_scenario("light = \"night\"\n", "s.toml").light,
            firetrack::sim::SceneLight::night);
  EXPECT_EQ(parse_scenario("light = \"day\"\n", "s.toml").light, firetrack::sim::SceneLight::day);
  // Every scenario of the tree still loads, those without the key by day.
  for (const auto& entry : std::filesystem::directory_iterator(scenarios_dir())) {
    if (entry.path().extension() != ".toml") continue;
    const Scenario scenario = load_scenario(entry.path());
    const bool night = entry.path().filename() == "night_25_25.toml";
    EXPECT_EQ(scenario.light,
              night ? firetrack::sim::SceneLight::night : firetrack::sim::SceneLight::day)
        << entry.path();
  }
}

TEST(ScenarioLight, AnUnknownLevelOrAWrongTypeIsRefusedAtItsLine) {
  const std::string unknown = message_of("seed = 3\nlight = \"moonlit\"\n");
  EXPECT_THAT(unknown, HasSubstr("s.toml:2: light:"));
  EXPECT_THAT(unknown, HasSubstr("\"moonlit\""));
  EXPECT_THAT(unknown, HasSubstr("\"night\""));
  EXPECT_THAT(message_of("light = 0.5\n"), HasSubstr("s.toml:1: light:"));
  EXPECT_THAT(message_of("[camera]\nlight = \"night\"\n"),
              HasSubstr("s.toml:2: camera.light: unknown key"));
}

TEST(ScenarioLight, IsWrittenAndReadBack) {
  Scenario scenario;
  scenario.light = firetrack::sim::SceneLight::dusk;
  const std::string written = firetrack::sim::scenario_toml(scenario);
  EXPECT_THAT(written, HasSubstr("\nlight = \"dusk\"\n"));
  EXPECT_EQ(parse_scenario(written, "written.toml").light, firetrack::sim::SceneLight::dusk);
}

// The root's described keys have their row in docs/simulator.md's table of
// the top level.
TEST(ScenarioLight, TheRootsDescribedKeysAreDocumented) {
  std::ifstream doc(std::filesystem::path(FIRETRACK_SOURCE_DIR) / "docs" / "simulator.md");
  const std::string text((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
  const std::size_t top = text.find("### Top level");
  ASSERT_NE(top, std::string::npos);
  const std::string section = text.substr(top, text.find("\n### ", top + 1) - top);
  for (const auto& key : firetrack::sim::scenario_root_keys()) {
    EXPECT_THAT(section, HasSubstr("| `" + key.info.key + "` |")) << key.info.key;
  }
}
