// scenario_toml: a scenario written and read back is the same scenario, for
// every table (each kind of [[fault]] with its own keys), so that a trial of
// firetrack-campaign re-runs alone from its file; and every plain table the
// reader describes is written, so that a table added to the reader but not
// to the writer fails here rather than drops out of a trial's file.

#include <gtest/gtest.h>

#include <string>

#include "firetrack/sim/scenario.hpp"

namespace {

using firetrack::sim::FaultKind;
using firetrack::sim::parse_scenario;
using firetrack::sim::Scenario;
using firetrack::sim::scenario_toml;

// Nothing at its default, every table, each fault's own key.
const std::string kRich = R"(duration_s = 300.0
seed = 9007199254740993
[robot]
height_m = 20.0
link_m = 0.5
theta1_zero_error_deg = -0.3
theta2_zero_error_deg = 0.123456789
[camera]
width = 1280
height = 720
mount_error_deg = [0.1, 0.5, -0.5]
latency_ms = 87.5
distortion = [-0.1, 0.01, 0.001, -0.002, 0.0005]
[water]
pressure_mpa = 1.2
pressure_drift = 0.1
wind_mps = [2.0, -1.5]
drag_per_m = 0.0274729981
[[alarm]]
at_s = 1.5
clear_s = 100.0
[[alarm]]
at_s = 150.0
[[fire]]
x_m = 30.0
y_m = -12.5
diameter_m = 2.5
reignite_after_s = 20.0
[[fire]]
x_m = -3.0
y_m = 4.0
start_s = 10.0
[[distractor]]
kind = "car"
x_m = 5.0
y_m = 6.0
size_m = 3.0
[[fault]]
kind = "axis_fault"
at_s = 40.0
duration_s = 5.0
axis = 2
[[fault]]
kind = "output_failed"
at_s = 50.0
output = "pump"
[[fault]]
kind = "alarm_chatter"
at_s = 60.0
duration_s = 1.0
toggle_s = 0.03
[[fault]]
kind = "estop"
at_s = 70.0
)";

TEST(ScenarioWriter, AScenarioWrittenReadsBackAsTheSameScenario) {
  const Scenario original = parse_scenario(kRich, "rich.toml");
  const std::string written = scenario_toml(original);
  const Scenario read = parse_scenario(written, "written.toml");
  EXPECT_EQ(scenario_toml(read), written);
  EXPECT_EQ(read.seed, 9007199254740993ULL);
  EXPECT_DOUBLE_EQ(read.robot.theta2_zero_error_deg, 0.123456789);
  EXPECT_DOUBLE_EQ(read.water.drag_per_m, 0.0274729981);
  EXPECT_DOUBLE_EQ(read.camera.latency_ms, 87.5);
  EXPECT_EQ(read.camera.width, 1280);
  ASSERT_EQ(read.alarms.size(), 2u);
  EXPECT_EQ(read.alarms[0].clear_s, 100.0);
  EXPECT_FALSE(read.alarms[1].clear_s.has_value());
  ASSERT_EQ(read.fires.size(), 2u);
  EXPECT_EQ(read.fires[0].reignite_after_s, 20.0);
  EXPECT_FALSE(read.fires[1].reignite_after_s.has_value());
  EXPECT_DOUBLE_EQ(read.fires[1].start_s, 10.0);
  ASSERT_EQ(read.distractors.size(), 1u);
  EXPECT_DOUBLE_EQ(read.distractors[0].size_m, 3.0);
  ASSERT_EQ(read.faults.size(), 4u);
  EXPECT_EQ(read.faults[0].kind, FaultKind::axis_fault);
  EXPECT_EQ(read.faults[0].axis, 2);
  EXPECT_EQ(read.faults[0].duration_s, 5.0);
  EXPECT_EQ(read.faults[1].output, "pump");
  EXPECT_FALSE(read.faults[1].duration_s.has_value());
  EXPECT_DOUBLE_EQ(read.faults[2].toggle_s, 0.03);
  EXPECT_EQ(read.faults[3].kind, FaultKind::estop);
}

TEST(ScenarioWriter, EveryPlainTableTheReaderDescribesIsWritten) {
  Scenario scenario;
  scenario.fires.emplace_back();
  scenario.fires.back().reignite_after_s = 30.0;  // optional: written only where set
  scenario.fires.back().max_diameter_m = 2.0;
  const std::string written = scenario_toml(scenario);
  for (const firetrack::config::SectionInfo& section : firetrack::sim::scenario_sections()) {
    const bool written_as_table = written.find("\n[" + section.path + "]\n") != std::string::npos;
    const bool written_as_array = written.find("\n[[" + section.path + "]]\n") != std::string::npos;
    EXPECT_TRUE(written_as_table || written_as_array)
        << "[" << section.path << "] is not written by scenario_toml";
    for (const firetrack::config::KeyInfo& key : section.keys) {
      // Deprecated, in place of dose_l_per_m2: its own test below.
      if (key.key == "extinguish_dose_s") continue;
      EXPECT_NE(written.find("\n" + key.key + " = "), std::string::npos)
          << section.path << "." << key.key << " is not written";
    }
  }
}

TEST(ScenarioWriter, AFireGivenInTheDeprecatedSecondsReadsBackAsItWas) {
  Scenario scenario;
  scenario.fires.emplace_back();
  scenario.fires.back().extinguish_dose_s = 8.0;
  const Scenario read = parse_scenario(scenario_toml(scenario), "written.toml");
  ASSERT_EQ(read.fires.size(), 1u);
  EXPECT_EQ(read.fires[0].extinguish_dose_s, 8.0);
}

}  // namespace
