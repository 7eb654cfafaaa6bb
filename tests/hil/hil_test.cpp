// Whole incidents through the real control code against the simulated
// robot, camera, water jet and fire. Each run asserts its figures.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "firetrack/app/config.hpp"
#include "firetrack/app/sim_incident.hpp"
#include "firetrack/control/control_config.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack::app {
namespace {

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

struct IncidentRun {
  IncidentReport report;
  std::string log;  // the transitions, for a failure message
};

IncidentRun run_scenario(const std::string& scenario_name) {
  const FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  const sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / scenario_name);
  IncidentRun result;
  result.report = run_incident(config, scenario);
  result.log = to_json(result.report).dump(1);
  return result;
}

// The bounds every spraying run must meet (issue 4): put out, the water
// on the fire within 30 s of the alarm, the final landing error at most
// 0.5 m.
void expect_extinguished(const IncidentRun& run) {
  const IncidentReport& report = run.report;
  EXPECT_EQ(report.outcome, "extinguished") << run.log;
  for (const FireReport& fire : report.fires) {
    if (!fire.inside_radius) continue;
    ASSERT_TRUE(fire.water_on_target_s) << run.log;
    ASSERT_TRUE(fire.final_landing_error_m) << run.log;
    EXPECT_LE(*fire.final_landing_error_m, 0.5) << run.log;
    ASSERT_TRUE(fire.extinguished_s) << run.log;
  }
}

void expect_first_water_within_30_s(const IncidentRun& run) {
  ASSERT_FALSE(run.report.fires.empty());
  ASSERT_TRUE(run.report.fires.front().water_on_target_s) << run.log;
  EXPECT_LE(*run.report.fires.front().water_on_target_s, 30.0) << run.log;
}

class PaperLayout : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperLayout, FoundAimedAndExtinguished) {
  const IncidentRun result = run_scenario(GetParam());
  expect_extinguished(result);
  expect_first_water_within_30_s(result);
}

INSTANTIATE_TEST_SUITE_P(Hil, PaperLayout,
                         ::testing::Values("paper_15_15.toml", "paper_25_25.toml",
                                           "paper_35_35.toml", "paper_45_45.toml"));

class Disturbance : public ::testing::TestWithParam<const char*> {};

TEST_P(Disturbance, TheClosedLoopStillPutsTheWaterOnTheFire) {
  const IncidentRun result = run_scenario(GetParam());
  expect_extinguished(result);
  expect_first_water_within_30_s(result);
}

INSTANTIATE_TEST_SUITE_P(Hil, Disturbance,
                         ::testing::Values("crosswind.toml", "pressure_drift.toml",
                                           "joint2_zero_error.toml", "mount_error.toml",
                                           "wrong_pressure.toml"));

class Edge : public ::testing::TestWithParam<const char*> {};

TEST_P(Edge, Extinguished) { expect_extinguished(run_scenario(GetParam())); }

INSTANTIATE_TEST_SUITE_P(Hil, Edge,
                         ::testing::Values("edge_radius_60.toml", "below_robot.toml",
                                           "centre_column.toml", "two_fires.toml"));

TEST(HilEdge, AFireOutsideTheRadiusIsReportedButNeverSprayed) {
  const IncidentRun result = run_scenario("outside_radius.toml");
  EXPECT_EQ(result.report.outcome, "burning") << result.log;
  EXPECT_EQ(result.report.water_released_s, 0.0) << result.log;
  ASSERT_EQ(result.report.fires.size(), 1u);
  EXPECT_FALSE(result.report.fires[0].inside_radius);
  EXPECT_TRUE(result.report.fires[0].detected_s) << result.log;
}

TEST(HilFalseAlarm, GlareAndReflectionsReleaseNoWater) {
  const IncidentRun result = run_scenario("false_alarm_glare.toml");
  EXPECT_EQ(result.report.outcome, "no_fire_found") << result.log;
  EXPECT_EQ(result.report.water_released_s, 0.0) << result.log;
}

struct FaultCase {
  const char* scenario;
  const char* reason;  // the supervisor's fault reason
};

class Fault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(Fault, TheSafeStateWithin200MsOfTheInjection) {
  const IncidentRun result = run_scenario(GetParam().scenario);
  ASSERT_EQ(result.report.faults.size(), 1u) << result.log;
  ASSERT_TRUE(result.report.faults[0].safe_s) << result.log;
  EXPECT_LE(*result.report.faults[0].safe_s, 0.2) << result.log;
  // It struck while spraying: water had been released.
  EXPECT_GT(result.report.water_released_s, 0.0) << result.log;
  std::string fault_reason;
  for (const TransitionReport& transition : result.report.transitions) {
    if (transition.to == "fault") fault_reason = transition.reason;
  }
  EXPECT_EQ(fault_reason, GetParam().reason) << result.log;
}

INSTANTIATE_TEST_SUITE_P(
    Hil, Fault,
    ::testing::Values(FaultCase{"fault_camera_stall.toml", "camera_stall"},
                      FaultCase{"fault_camera_failed.toml", "camera_failed"},
                      FaultCase{"fault_axis_comm_loss.toml", "axis_communication_lost"},
                      FaultCase{"fault_axis_drive.toml", "axis_fault"},
                      FaultCase{"fault_filter_stuck.toml", "filter_not_in_position"},
                      FaultCase{"fault_flow_lost.toml", "flow_lost"},
                      FaultCase{"fault_estop.toml", "estop"},
                      FaultCase{"fault_output_failed.toml", "output_failed"}),
    [](const ::testing::TestParamInfo<FaultCase>& info) { return std::string(info.param.reason); });

// The flow switch never confirms water: the valve is closed again once the
// configured time for the water to arrive has passed.
TEST(HilFault, NoWaterAtAllClosesTheValveAfterTheFlowConfirmTimeout) {
  const IncidentRun result = run_scenario("fault_no_water.toml");
  EXPECT_EQ(result.report.outcome, "fault") << result.log;
  ASSERT_FALSE(result.report.transitions.empty());
  EXPECT_EQ(result.report.transitions.back().reason, "no_water_flow") << result.log;
  const FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  EXPECT_GT(result.report.water_released_s, 0.0) << result.log;
  EXPECT_LE(result.report.water_released_s, config.control.compensate.flow_confirm_timeout_s + 0.2)
      << result.log;
}

// Configured fail-operational, a camera stall leaves the water on the fire
// at the held aim for fail_operational_max_s, then closes it; any other
// fault closes it at once.
TEST(HilFailOperational, ACameraStallKeepsTheWaterOnForTheConfiguredTimeOnly) {
  const sim::Scenario scenario =
      sim::load_scenario(kSource / "scenarios" / "fault_camera_stall.toml");
  const FiretrackConfig stopping = load_config(kSource / "config" / "sim.toml");
  FiretrackConfig keeping = stopping;
  keeping.control.faults.safe_state[control::TransitionReason::camera_stall] =
      control::SafeState::keep_water;
  keeping.control.faults.fail_operational_max_s = 15.0;

  const IncidentReport stopped = run_incident(stopping, scenario);
  const IncidentReport kept = run_incident(keeping, scenario);
  const std::string log = to_json(kept).dump(1);
  ASSERT_EQ(kept.faults.size(), 1u) << log;
  ASSERT_TRUE(kept.faults[0].safe_s) << log;
  // The water closes, and the axes are halted, once the kept time is over.
  EXPECT_NEAR(*kept.faults[0].safe_s, 15.0, 0.3) << log;
  EXPECT_NEAR(kept.water_released_s - stopped.water_released_s, 15.0, 0.5) << log;

  sim::Scenario then_estop = scenario;
  then_estop.faults.push_back({sim::FaultKind::estop, 45.0, std::nullopt, 1, "valve"});
  const IncidentReport estopped = run_incident(keeping, then_estop);
  const std::string estop_log = to_json(estopped).dump(1);
  ASSERT_EQ(estopped.faults.size(), 2u) << estop_log;
  ASSERT_EQ(estopped.faults[1].kind, "estop") << estop_log;
  ASSERT_TRUE(estopped.faults[1].safe_s) << estop_log;
  EXPECT_LE(*estopped.faults[1].safe_s, 0.2) << estop_log;
}

// The alarm cleared while spraying a fire that is hard to put out: by
// default the water stops; configured to finish, the fire is put out first.
TEST(HilIncidentEnd, TheAlarmClearingStopsTheWaterOrLetsTheFireBeFinished) {
  sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "fault_camera_stall.toml");
  scenario.faults.clear();
  scenario.alarm.clear_s = 30.0;
  FiretrackConfig config = load_config(kSource / "config" / "sim.toml");

  const IncidentReport stopped = run_incident(config, scenario);
  const std::string stopped_log = to_json(stopped).dump(1);
  EXPECT_EQ(stopped.outcome, "burning") << stopped_log;
  ASSERT_FALSE(stopped.transitions.empty());
  EXPECT_EQ(stopped.transitions.back().from, "spray_track") << stopped_log;
  EXPECT_EQ(stopped.transitions.back().reason, "alarm_cleared") << stopped_log;

  config.control.incident.on_alarm_cleared = control::AlarmClearedAction::finish;
  const IncidentReport finished = run_incident(config, scenario);
  const std::string finished_log = to_json(finished).dump(1);
  EXPECT_EQ(finished.outcome, "extinguished") << finished_log;
  ASSERT_FALSE(finished.transitions.empty());
  EXPECT_EQ(finished.transitions.back().to, "idle") << finished_log;
  EXPECT_GT(finished.water_released_s, stopped.water_released_s + 20.0) << finished_log;
}

// Configured to idle after the fires are out, one full scan after the last
// fire looks for others; then the robot waits for a new alarm although this
// one is still raised.
TEST(HilIncidentEnd, AfterTheFiresAreOutOneFullScanThenIdleIfConfigured) {
  const sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "paper_25_25.toml");
  FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  config.control.incident.after_fires_out = control::AfterFiresOut::idle;
  const IncidentReport report = run_incident(config, scenario);
  const std::string log = to_json(report).dump(1);
  EXPECT_EQ(report.outcome, "extinguished") << log;
  ASSERT_GE(report.transitions.size(), 2u) << log;
  const TransitionReport& last = report.transitions.back();
  EXPECT_EQ(last.reason, "fires_out") << log;
  EXPECT_EQ(last.to, "idle") << log;
  const TransitionReport& before = report.transitions[report.transitions.size() - 2];
  EXPECT_EQ(before.reason, "fire_out") << log;
  // The scan in between covered every ring once (the first from where it started).
  EXPECT_GT(last.t_s - before.t_s, 20.0) << log;
}

// A camera mounted to look well above the nozzle (15 degrees higher than
// it) cannot see the fire once the aim is compensated: the controller says
// so, aims open loop, and turns the camera to the fire to check on it
// rather than take a flame out of view for a flame gone.
TEST(HilOpenLoop, WhereTheFireLeavesTheViewTheControllerSaysSoAndLooksBeforeJudging) {
  FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  config.robot.camera_mount.pitch_deg = 15.0;
  config.control.track.open_loop_check_after_s = 15.0;
  const sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "paper_25_25.toml");
  const IncidentReport report = run_incident(config, scenario);
  const std::string log = to_json(report).dump(1);
  bool said_open_loop = false;
  bool looked = false;
  bool took_absence_for_out = false;
  for (const TransitionReport& transition : report.transitions) {
    if (transition.to == "spray_track") {
      said_open_loop |= transition.detail.find("open loop") != std::string::npos;
    }
    looked |= transition.reason == "open_loop_check";
    took_absence_for_out |= transition.reason == "flame_absent";
  }
  EXPECT_TRUE(said_open_loop) << log;
  EXPECT_FALSE(took_absence_for_out) << log;
  ASSERT_EQ(report.fires.size(), 1u);
  ASSERT_TRUE(report.fires[0].first_landing_error_m) << log;
  // The open-loop aim alone (eq 8 and 9) puts the water on this fire.
  EXPECT_LE(*report.fires[0].first_landing_error_m, 1.0) << log;
  EXPECT_EQ(report.outcome, "extinguished") << log;
  // Put out by the water before the first look, or seen out when looking.
  if (!looked) {
    EXPECT_TRUE(report.fires[0].extinguished_s) << log;
  }
}

TEST(HilDeterminism, TheSameSeedGivesTheSameReport) {
  IncidentReport first = run_scenario("paper_25_25.toml").report;
  IncidentReport second = run_scenario("paper_25_25.toml").report;
  auto without_wall_clock = [](IncidentReport report) {
    report.wall_s = report.cycle_ms_p50 = report.cycle_ms_p99 = 0.0;
    return to_json(report).dump();
  };
  EXPECT_EQ(without_wall_clock(first), without_wall_clock(second));
}

}  // namespace
}  // namespace firetrack::app
