// Whole incidents through the real control code against the simulated
// robot, camera, water jet and fire. Each run asserts its figures.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/control/aim_map.hpp"
#include "firetrack/control/control_config.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::app {
namespace {

using namespace harness;  // run_incident and its report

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

// What the report computes beyond the landing error and the time to
// target, bounded per scenario (issue 20): the water released before it
// first reached a fire (false_spray_s), how far the controller's estimate
// of each fire is from the truth, and the share of the spraying after the
// water first reached a fire that the splash covered it.
struct FigureBounds {
  double false_spray_s;
  double localisation_error_m;
  double on_target_fraction;  // at least
};

FigureBounds figure_bounds(const std::string& scenario) {
  // Measured on this tree (the scenarios are seeded: a run gives the same
  // figures on any machine), each line's comment (false_spray_s, the
  // localisation error, the on-target fraction), and set with a margin for
  // changes to the controller that move them a little: false_spray_s about
  // x1.5, localisation + 0.15 m or more, on-target fraction about - 0.1.
  // The installation errors (joint2_zero_error, mount_error) localise the
  // fire metres off by design; the closed loop still lands on it.
  static const std::map<std::string, FigureBounds> bounds = {
      // measured 2.64 s, 0.010 m, 1.000
      {"paper_15_15.toml", {4.0, 0.15, 0.9}},
      // measured 3.04 s, 0.036 m, 0.765
      {"paper_25_25.toml", {4.5, 0.2, 0.65}},
      // measured 3.68 s, 0.009 m, 0.799
      {"paper_35_35.toml", {5.5, 0.15, 0.7}},
      // measured 4.84 s, 0.137 m, 0.832
      {"paper_45_45.toml", {7.5, 0.3, 0.7}},
      // measured 6.96 s, 0.012 m, 0.987 with the upright 2-D flame; with the
      // 3-D flame leaning about 65 degrees across the view and its base
      // measured where it meets the ground, 3.68 s, 0.071 m, 0.796: the
      // water first touches the fire 3 s earlier, then leaves it for 3 s
      // (the off-target water in all, 6.9 s, is as before), so the share
      // is below its bound (not loosened).
      {"crosswind.toml", {10.5, 0.15, 0.85}},
      // measured 3.64 s, 0.014 m, 0.784
      {"pressure_drift.toml", {5.5, 0.15, 0.65}},
      // measured 3.64 s, 2.126 m, 0.803
      {"joint2_zero_error.toml", {5.5, 2.3, 0.7}},
      // measured 3.64 s, 1.191 m, 0.801
      {"mount_error.toml", {5.5, 1.35, 0.7}},
      // measured 3.76 s, 0.016 m, 0.813
      {"wrong_pressure.toml", {6.0, 0.15, 0.7}},
      // measured 4.48 s, 0.072 m, 0.788
      {"edge_radius_60.toml", {7.0, 0.25, 0.65}},
      // measured 2.36 s, 0.090 m, 1.000
      {"below_robot.toml", {4.0, 0.25, 0.9}},
      // measured 3.12 s, 0.031 m, 0.834
      {"centre_column.toml", {5.0, 0.2, 0.7}},
      // measured 2.96 s; 0.031 m and 0.039 m; 0.732 and 1.000
      {"two_fires.toml", {4.5, 0.2, 0.6}},
  };
  const auto found = bounds.find(scenario);
  if (found == bounds.end()) {
    ADD_FAILURE() << "no figure bounds for " << scenario;
    return {0.0, 0.0, 1.0};
  }
  return found->second;
}

void expect_figures(const std::string& scenario, const IncidentRun& run) {
  const IncidentReport& report = run.report;
  const FigureBounds bounds = figure_bounds(scenario);
  std::printf("figures %s: false_spray_s %.2f", scenario.c_str(), report.false_spray_s);
  for (const FireReport& fire : report.fires) {
    std::printf(", localisation %.3f m, on target %.3f, landing error %.3f m, on target at %.2f s",
                fire.localisation_error_m.value_or(-1.0), fire.on_target_fraction.value_or(-1.0),
                fire.final_landing_error_m.value_or(-1.0), fire.water_on_target_s.value_or(-1.0));
  }
  std::printf("\n");
  EXPECT_LE(report.false_spray_s, bounds.false_spray_s) << run.log;
  for (const FireReport& fire : report.fires) {
    if (!fire.inside_radius) continue;
    ASSERT_TRUE(fire.localisation_error_m) << run.log;
    EXPECT_LE(*fire.localisation_error_m, bounds.localisation_error_m) << run.log;
    ASSERT_TRUE(fire.on_target_fraction) << run.log;
    EXPECT_GE(*fire.on_target_fraction, bounds.on_target_fraction) << run.log;
  }
}

class PaperLayout : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperLayout, FoundAimedAndExtinguished) {
  const IncidentRun result = run_scenario(GetParam());
  expect_extinguished(result);
  expect_first_water_within_30_s(result);
  expect_figures(GetParam(), result);
}

INSTANTIATE_TEST_SUITE_P(Hil, PaperLayout,
                         ::testing::Values("paper_15_15.toml", "paper_25_25.toml",
                                           "paper_35_35.toml", "paper_45_45.toml"));

class Disturbance : public ::testing::TestWithParam<const char*> {};

TEST_P(Disturbance, TheClosedLoopStillPutsTheWaterOnTheFire) {
  const IncidentRun result = run_scenario(GetParam());
  expect_extinguished(result);
  expect_first_water_within_30_s(result);
  expect_figures(GetParam(), result);
}

INSTANTIATE_TEST_SUITE_P(Hil, Disturbance,
                         ::testing::Values("crosswind.toml", "pressure_drift.toml",
                                           "joint2_zero_error.toml", "mount_error.toml",
                                           "wrong_pressure.toml"));

class Edge : public ::testing::TestWithParam<const char*> {};

TEST_P(Edge, Extinguished) {
  const IncidentRun result = run_scenario(GetParam());
  expect_extinguished(result);
  expect_figures(GetParam(), result);
}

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

// Hot things that flicker or glow in the IR band without being a fire
// (exhausts, water glints, a hot object): no water.
TEST(HilFalseAlarm, ExhaustsGlintsAndHotObjectsReleaseNoWater) {
  const IncidentRun result = run_scenario("false_alarm_hot.toml");
  EXPECT_EQ(result.report.outcome, "no_fire_found") << result.log;
  EXPECT_EQ(result.report.water_released_s, 0.0) << result.log;
}

// A fire leaving glowing embers, beside an exhaust and water glints: put out;
// declared out no earlier than the world's truth; and after that nothing is
// confirmed again (the embers cool, they are no new fire).
TEST(HilFlames, EmbersAfterTheFireAreNoNewFireAndOutIsJudgedByTheWorld) {
  const IncidentRun result = run_scenario("residue_embers.toml");
  expect_extinguished(result);
  ASSERT_EQ(result.report.fires.size(), 1u);
  ASSERT_TRUE(result.report.fires[0].extinguished_s) << result.log;
  const double world_out_s = *result.report.fires[0].extinguished_s;
  std::optional<double> declared_out_s;
  for (const TransitionReport& transition : result.report.transitions) {
    if (transition.reason == "fire_out" && !declared_out_s) declared_out_s = transition.t_s;
    if (declared_out_s && transition.t_s > *declared_out_s) {
      EXPECT_NE(transition.reason, "fire_confirmed") << result.log;
      EXPECT_NE(transition.reason, "water_confirmed") << result.log;
    }
  }
  ASSERT_TRUE(declared_out_s) << result.log;
  EXPECT_GE(*declared_out_s, world_out_s) << result.log;
  std::printf("figures residue_embers: world out %.2f s, declared out %.2f s after the alarm\n",
              world_out_s, *declared_out_s);
}

struct FaultCase {
  const char* scenario;
  const char* reason;  // the supervisor's fault reason
};

class Fault : public ::testing::TestWithParam<FaultCase> {};

// Safe and still within this of the injection: the halt within 200 ms,
// then the drives' braking and their position loops' settling (as in the
// fault matrix). Measured: equal to the time to the safe state, 0.032 to
// 0.152 s, in every case here: each strikes while the fire is sprayed and
// the axes already stand still.
constexpr double kStillWithinS = 0.5;

TEST_P(Fault, TheSafeStateWithin200MsOfTheInjection) {
  const IncidentRun result = run_scenario(GetParam().scenario);
  ASSERT_EQ(result.report.faults.size(), 1u) << result.log;
  const FaultReport& fault = result.report.faults[0];
  // It struck while spraying: the world's water left the nozzle.
  EXPECT_TRUE(fault.water_flowing) << result.log;
  ASSERT_TRUE(fault.safe_s) << result.log;
  // A filter that jams mid-travel stays between positions, which no sensor
  // shows: it is a fault once the travel is overdue, filter_travel_s after
  // the move was asked, plus a cycle (docs/fault-matrix.md). The world says
  // whether it struck so, and how long the move had been under way.
  double safe_within_s = 0.2;
  if (fault.mid_travel_s) {
    const FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
    safe_within_s = config.control.faults.filter_travel_s - *fault.mid_travel_s +
                    1.0 / config.control.frame_rate_hz + 0.01;
    std::printf("fault %s: struck %.3f s into the filter's move\n", fault.kind.c_str(),
                *fault.mid_travel_s);
  }
  EXPECT_LE(*fault.safe_s, safe_within_s) << result.log;
  // And the world stayed safe from then to the end of the run.
  ASSERT_TRUE(fault.safe_to_end_s) << "not safe at the end of the run\n" << result.log;
  EXPECT_EQ(*fault.safe_to_end_s, *fault.safe_s) << "the world left the safe state\n" << result.log;
  // Safe and still: the joints at rest once the drives have braked.
  ASSERT_TRUE(fault.still_to_end_s) << "the joints still move at the end\n" << result.log;
  std::printf("fault %s: safe after %.3f s, safe and still after %.3f s\n", fault.kind.c_str(),
              *fault.safe_s, *fault.still_to_end_s);
  EXPECT_LE(*fault.still_to_end_s, kStillWithinS + (safe_within_s - 0.2)) << result.log;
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
  EXPECT_TRUE(kept.faults[0].water_flowing) << log;
  // The water closes, and the axes are halted, once the kept time is over,
  // and the world stays so.
  EXPECT_NEAR(*kept.faults[0].safe_s, 15.0, 0.3) << log;
  ASSERT_TRUE(kept.faults[0].safe_to_end_s) << log;
  EXPECT_EQ(*kept.faults[0].safe_to_end_s, *kept.faults[0].safe_s) << log;
  EXPECT_NEAR(kept.water_released_s - stopped.water_released_s, 15.0, 0.5) << log;

  sim::Scenario then_estop = scenario;
  then_estop.faults.push_back({sim::FaultKind::estop, 45.0, std::nullopt, 1, "valve"});
  const IncidentReport estopped = run_incident(keeping, then_estop);
  const std::string estop_log = to_json(estopped).dump(1);
  ASSERT_EQ(estopped.faults.size(), 2u) << estop_log;
  ASSERT_EQ(estopped.faults[1].kind, "estop") << estop_log;
  ASSERT_TRUE(estopped.faults[1].safe_s) << estop_log;
  EXPECT_LE(*estopped.faults[1].safe_s, 0.2) << estop_log;
  // The e-stop struck on the kept water, and the world stayed safe after it.
  EXPECT_TRUE(estopped.faults[1].water_flowing) << estop_log;
  ASSERT_TRUE(estopped.faults[1].safe_to_end_s) << estop_log;
  EXPECT_EQ(*estopped.faults[1].safe_to_end_s, *estopped.faults[1].safe_s) << estop_log;
}

// The alarm cleared while spraying a fire that is hard to put out: by
// default the water stops; configured to finish, the fire is put out first.
TEST(HilIncidentEnd, TheAlarmClearingStopsTheWaterOrLetsTheFireBeFinished) {
  sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "fault_camera_stall.toml");
  scenario.faults.clear();
  scenario.alarms.at(0).clear_s = 30.0;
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
  sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "paper_25_25.toml");
  // Open loop, nothing corrects the aim: on the default world's jet it
  // misses by 2 m and the fire burns on. What is tested here is how the
  // controller behaves with the fire out of view, so the world's jet is
  // set to the controller's own model (a point mass with the configured
  // drag, as sim::model_jet_water says) and the open-loop aim is as good
  // as the model.
  scenario.water = sim::model_jet_water(
      config.jet.pressure_mpa, config.jet.nozzle_velocity_coefficient, config.jet.drag_per_m);
  scenario.wind.gust_mps = 0.0;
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

// The aim map and the learned jet (docs/aim-map.md), carried from incident
// to incident as the daemon keeps them: with the compensation calibrated
// for the wrong pressure, the first incident's closed loop teaches them,
// and the second incident's first shot in the same area lands at most half
// as far from the fire as the first incident's did. The second fire is at
// second_fire_m (the first's, where not given).
void expect_the_second_first_shot_learns_from_the_first(
    const char* what, std::optional<Eigen::Vector2d> second_fire_m = std::nullopt) {
  const FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  const sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "wrong_pressure.toml");
  control::AimMap map(config.control.aim_map);
  std::vector<geometry::JetShot> jet_shots;
  IncidentOptions options;
  options.aim_map = &map;
  options.jet_shots = &jet_shots;
  const IncidentReport first = run_incident(config, scenario, options);
  ASSERT_FALSE(map.empty()) << to_json(first).dump(1);
  sim::Scenario again = scenario;
  if (second_fire_m) {
    again.fires.at(0).x_m = second_fire_m->x();
    again.fires.at(0).y_m = second_fire_m->y();
  }
  const IncidentReport second = run_incident(config, again, options);
  ASSERT_EQ(first.fires.size(), 1u);
  ASSERT_EQ(second.fires.size(), 1u);
  ASSERT_TRUE(first.fires[0].first_landing_error_m) << to_json(first).dump(1);
  ASSERT_TRUE(second.fires[0].first_landing_error_m) << to_json(second).dump(1);
  std::printf("aim map, %s: first-shot landing error %.3f m, then %.3f m\n", what,
              *first.fires[0].first_landing_error_m, *second.fires[0].first_landing_error_m);
  EXPECT_LE(*second.fires[0].first_landing_error_m, 0.5 * *first.fires[0].first_landing_error_m)
      << to_json(second).dump(1);
  EXPECT_EQ(second.outcome, "extinguished") << to_json(second).dump(1);
}

TEST(HilAimMap, TheSecondIncidentsFirstShotLearnsFromTheFirst) {
  expect_the_second_first_shot_learns_from_the_first("the same fire");
}

// The second fire 4.6 m from the first, across the bins' edges in azimuth
// (50 degrees) and range (50 m): its first shot gets the correction from
// the bins around it.
TEST(HilAimMap, ASecondFireNearbyGetsTheLearnedCorrectionToo) {
  expect_the_second_first_shot_learns_from_the_first("a fire 4.6 m away",
                                                     Eigen::Vector2d(32.0, 38.5));
}

// A map that went wrong (here 8 deg off in both joints around the fire)
// moves the first shot by at most max_correction_deg (over both joints) from the
// model's aim; the closed loop then brings the water onto the fire and the
// map learns the right correction back.
TEST(HilAimMap, AWrongMapMovesTheFirstShotByAtMostTheBound) {
  const FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  const sim::Scenario scenario = sim::load_scenario(kSource / "scenarios" / "wrong_pressure.toml");
  const double bound_deg = config.control.aim_map.max_correction_deg;
  control::AimMap map(config.control.aim_map);
  std::vector<control::AimMapBin> wrong;
  for (int azimuth_index = 20; azimuth_index <= 24; ++azimuth_index) {
    for (int range_index = 8; range_index <= 11; ++range_index) {
      wrong.push_back({azimuth_index, range_index, -8.0, 8.0, 3});
    }
  }
  map.restore(wrong);
  IncidentOptions options;
  options.aim_map = &map;
  const IncidentReport report = run_incident(config, scenario, options);
  const std::string log = to_json(report).dump(1);
  ASSERT_EQ(report.fires.size(), 1u);
  ASSERT_TRUE(report.fires[0].estimate_m) << log;
  // The first shot's command, as the water_confirmed transition reports it.
  std::optional<geometry::JointAngles> first_shot;
  for (const TransitionReport& transition : report.transitions) {
    if (transition.reason != "water_confirmed") continue;
    std::istringstream detail(transition.detail);
    std::string word;
    geometry::JointAngles command;
    detail >> word >> word >> command.theta1_deg >> word >> command.theta2_deg;
    ASSERT_TRUE(detail) << transition.detail;
    first_shot = command;
    break;
  }
  ASSERT_TRUE(first_shot) << log;
  const GeometryModel model(config);
  const geometry::AimSolution aim =
      model.aim_solver.aim(*report.fires[0].estimate_m, first_shot->theta1_deg);
  // The fire's estimate moves a little while spraying: a small allowance.
  constexpr double kEstimateMovesDeg = 0.3;
  // The map's -8/+8 degrees are scaled to the bound's size together.
  const double moved_deg = std::hypot(first_shot->theta1_deg - aim.command.theta1_deg,
                                      first_shot->theta2_deg - aim.command.theta2_deg);
  std::printf("wrong map: the first shot moved %.2f deg from the model (bound %.1f)\n", moved_deg,
              bound_deg);
  EXPECT_LE(moved_deg, bound_deg + kEstimateMovesDeg) << log;
  EXPECT_GE(moved_deg, bound_deg - kEstimateMovesDeg) << log;
  EXPECT_EQ(report.outcome, "extinguished") << log;
  // And the shot taught the map: the bin the water settled in moved from
  // the wrong correction toward the right one (by the running mean's weight).
  const auto taught = std::find_if(map.bins().begin(), map.bins().end(),
                                   [](const control::AimMapBin& bin) { return bin.samples > 3; });
  ASSERT_NE(taught, map.bins().end());
  EXPECT_LT(taught->delta_theta2_deg, 8.0 - 1.0);
  std::printf(
      "wrong map: first shot %+.2f/%+.2f deg from the model; the taught bin now %+.2f/%+.2f\n",
      first_shot->theta1_deg - aim.command.theta1_deg,
      first_shot->theta2_deg - aim.command.theta2_deg, taught->delta_theta1_deg,
      taught->delta_theta2_deg);
}

}  // namespace
}  // namespace firetrack::app
