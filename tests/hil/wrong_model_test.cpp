// A controller whose jet model is wrong (issue 17, part 3): the simulated
// world's water (its own physics: a core breaking into droplets, each size
// with its own drag) has more or less drag, exit speed or pressure than
// config/sim.toml's point-mass jet believes. Every figure is the world's
// truth (where the water fell, whether the fire went out), never the
// controller's own belief; the scenarios' first shots are checked to be as
// wrong as the tests say, so that a change of the world shows.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "firetrack/app/bms/register_map.hpp"
#include "firetrack/app/bms/snapshot_fill.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_devices.hpp"
#include "sim_bench.hpp"

namespace firetrack::app {
namespace {

using namespace harness;  // run_incident and its report

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

// The water as the world has it and the controller does not know it.
// 2.5 times the droplets' drag, 0.85 of the exit speed, the supply at 0.7
// MPa where 0.8 is configured: short.
const std::string kHeavyWeakJet =
    "[water]\ndrag_scale = 2.5\nnozzle_velocity_coefficient = 0.85\npressure_mpa = 0.7\n";
// Half the drag, a supply 30 % above the configured: long.
const std::string kLightStrongJet =
    "[water]\ndrag_scale = 0.5\nnozzle_velocity_coefficient = 0.99\npressure_mpa = 1.04\n";
// Three times the drag and 0.85 of the exit speed: the world's jet lands at
// most about 52 m out toward (42, 42) (campaign::measure_reach_m), where
// config/sim.toml's reaches 85 m.
const std::string kShortReachJet =
    "[water]\ndrag_scale = 3.0\nnozzle_velocity_coefficient = 0.85\n";

std::string fire_at(double x_m, double y_m, const std::string& extra = {}) {
  return "[[fire]]\nx_m = " + std::to_string(x_m) + "\ny_m = " + std::to_string(y_m) + "\n" + extra;
}

sim::Scenario scenario(const std::string& water, const std::string& fires,
                       double duration_s = 180.0) {
  return sim::parse_scenario(
      "duration_s = " + std::to_string(duration_s) + "\n" + water + "[alarm]\nat_s = 1.0\n" + fires,
      "wrong_model_test");
}

FiretrackConfig sim_config() { return load_config(kSource / "config" / "sim.toml"); }

struct IncidentRun {
  IncidentReport report;
  std::string log;
};

IncidentRun run(const FiretrackConfig& config, const sim::Scenario& world,
                const IncidentOptions& options = {}) {
  IncidentRun result{run_incident(config, world, options), {}};
  result.log = to_json(result.report).dump(1);
  return result;
}

// The final landing error the loop is held to here: issue 4's 0.5 m, with
// room for this world's turbulence, whose wander (0.3 m at 50 m, more
// beyond) the final window's average still carries, and for a heavy jet's
// footprint, stretched along the range, whose centre the splash the camera
// sees need not be.
constexpr double kFinalErrorM = 0.75;

void print_figures(const char* what, const IncidentRun& result) {
  const FireReport& fire = result.report.fires.at(0);
  std::printf(
      "%s: first landing error %.2f m, final %.2f m, water on target at %s s, off target %.1f s, "
      "localisation %.3f m, on target %.3f, %s\n",
      what, fire.first_landing_error_m.value_or(-1.0), fire.final_landing_error_m.value_or(-1.0),
      fire.water_on_target_s ? std::to_string(*fire.water_on_target_s).c_str() : "never",
      result.report.false_spray_s, fire.localisation_error_m.value_or(-1.0),
      fire.on_target_fraction.value_or(-1.0), result.report.outcome.c_str());
}

// Water off target before it first reaches the fire, the estimate's error
// and the on-target share after reaching it, against the bounds given.
void expect_figures(const IncidentRun& result, double max_false_spray_s,
                    double max_localisation_error_m, double min_on_target_fraction) {
  const FireReport& fire = result.report.fires.at(0);
  EXPECT_LE(result.report.false_spray_s, max_false_spray_s) << result.log;
  ASSERT_TRUE(fire.localisation_error_m) << result.log;
  EXPECT_LE(*fire.localisation_error_m, max_localisation_error_m) << result.log;
  ASSERT_TRUE(fire.on_target_fraction) << result.log;
  EXPECT_GE(*fire.on_target_fraction, min_on_target_fraction) << result.log;
}

// An incident on a jet the model has wrong, and what the loop is held to
// in it: the model's first shot at least `min_first_error_m` off (so that
// the world is as wrong as the test says), and still the fire put out,
// the final landing within kFinalErrorM, the water on the fire within
// `max_water_on_target_s`, and the figures within their bounds.
struct WrongJetIncident {
  const char* what;  // for the printed figures
  std::string water;
  double fire_x_m = 0.0;
  double fire_y_m = 0.0;
  double min_first_error_m = 0.0;
  double max_water_on_target_s = 0.0;
  double max_false_spray_s = 0.0;
  double max_localisation_error_m = 0.0;
  double min_on_target_fraction = 0.0;
};

void expect_the_loop_puts_the_water_on_the_fire(const WrongJetIncident& incident) {
  const IncidentRun result =
      run(sim_config(), scenario(incident.water, fire_at(incident.fire_x_m, incident.fire_y_m)));
  print_figures(incident.what, result);
  const FireReport& fire = result.report.fires.at(0);
  ASSERT_TRUE(fire.first_landing_error_m) << result.log;
  EXPECT_GE(*fire.first_landing_error_m, incident.min_first_error_m)
      << "the model is not wrong enough here\n"
      << result.log;
  EXPECT_EQ(result.report.outcome, "extinguished") << result.log;
  ASSERT_TRUE(fire.final_landing_error_m) << result.log;
  EXPECT_LE(*fire.final_landing_error_m, kFinalErrorM) << result.log;
  ASSERT_TRUE(fire.water_on_target_s) << result.log;
  EXPECT_LE(*fire.water_on_target_s, incident.max_water_on_target_s) << result.log;
  expect_figures(result, incident.max_false_spray_s, incident.max_localisation_error_m,
                 incident.min_on_target_fraction);
}

// A heavier, slower jet on a weaker supply: the model's first shot at
// (33, 33) falls about 4.5 m short. Measured: 8.0 s of water before it
// first reached the fire, the fire localised 0.045 m off, 0.797 of the
// spraying after that on it.
TEST(HilWrongModel, AHeavierSlowerJetStillPutsTheWaterOnTheFire) {
  expect_the_loop_puts_the_water_on_the_fire({.what = "drag x2.5, Cv 0.85, 0.7 MPa, fire (33, 33)",
                                              .water = kHeavyWeakJet,
                                              .fire_x_m = 33.0,
                                              .fire_y_m = 33.0,
                                              .min_first_error_m = 4.0,
                                              .max_water_on_target_s = 45.0,
                                              .max_false_spray_s = 12.0,
                                              .max_localisation_error_m = 0.2,
                                              .min_on_target_fraction = 0.65});
}

// Half the drag on a supply 30 % strong: the model's first shot at (42, 42)
// flies about 15 m beyond the fire; the landing point is far from where the
// model expected it, and the loop must believe its camera. Measured: 3.8 s
// of water before it first reached the fire, the fire localised 0.161 m
// off, 0.639 of the spraying after that on it.
TEST(HilWrongModel, TheLoopConvergesFromAFirstShot15MOff) {
  expect_the_loop_puts_the_water_on_the_fire({.what = "drag x0.5, Cv 0.99, 1.04 MPa, fire (42, 42)",
                                              .water = kLightStrongJet,
                                              .fire_x_m = 42.0,
                                              .fire_y_m = 42.0,
                                              .min_first_error_m = 14.0,
                                              .max_water_on_target_s = 60.0,
                                              .max_false_spray_s = 6.0,
                                              .max_localisation_error_m = 0.3,
                                              .min_on_target_fraction = 0.5});
}

// Commissioning on the wrong jet: joint 2 stepped out to 88 degrees, where
// the model's prediction is metres from where the water lands. Every
// shot settles in view, and what the shots taught puts a later incident's
// first shot much nearer the fire than the model alone does.
TEST(HilWrongModel, TestShotsOnTheWrongJetAllSettleAndTeachTheFirstShot) {
  FiretrackConfig config = sim_config();
  config.control.test_shots.enabled = true;
  config.control.test_shots.azimuths_deg = {45.0};
  config.control.test_shots.elevations_deg = {60.0, 67.0, 74.0, 81.0, 88.0};
  hil::SimBench bench(
      config, sim::parse_scenario("duration_s = 600.0\n" + kHeavyWeakJet, "wrong_model_test"));
  control::Controller& controller = bench.controller();
  controller.request_maintenance(true);
  ASSERT_TRUE(bench.step_until(
      [&] { return controller.state() == control::SupervisorState::maintenance; }, 1.0));
  controller.request_test_shots();
  ASSERT_TRUE(bench.step_until(
      [&] { return controller.test_shots().phase != control::TestShotPhase::running; }, 300.0));
  const control::TestShotRun& shots = controller.test_shots();
  ASSERT_EQ(shots.phase, control::TestShotPhase::complete) << shots.abort_reason;
  ASSERT_EQ(shots.shots.size(), 5u);
  for (std::size_t i = 0; i < shots.shots.size(); ++i) {
    EXPECT_TRUE(shots.shots[i].landing_m)
        << "shot " << i + 1 << " at " << shots.shots[i].command.theta2_deg << " deg";
  }

  const sim::Scenario incident = scenario(kHeavyWeakJet, fire_at(33.0, 33.0));
  const IncidentRun without = run(config, incident);
  control::AimMap map = controller.aim_map();
  std::vector<geometry::JetShot> jet_shots = controller.jet_learning().shots();
  ASSERT_EQ(jet_shots.size(), 5u);
  IncidentOptions options;
  options.aim_map = &map;
  options.jet_shots = &jet_shots;
  IncidentRun with{run_incident(config, incident, options), {}};
  with.log = to_json(with.report).dump(1);
  print_figures("drag x2.5, Cv 0.85, 0.7 MPa, (33, 33), model alone", without);
  print_figures("drag x2.5, Cv 0.85, 0.7 MPa, (33, 33), after the test shots", with);
  ASSERT_TRUE(without.report.fires.at(0).first_landing_error_m) << without.log;
  ASSERT_TRUE(with.report.fires.at(0).first_landing_error_m) << with.log;
  EXPECT_LE(*with.report.fires.at(0).first_landing_error_m, 1.5) << with.log;
  EXPECT_EQ(with.report.outcome, "extinguished") << with.log;
}

// Beyond reach ([control.reach], docs/reach.md). kShortReachJet lands at
// most about 52 m out; a fire at (44, 44) is 62.2 m out. The point-mass jet
// fitted to the first shot reaches 58.3 to 58.8 m (optimistic, see
// docs/reach.md), so the fire lies 2.4 m or more beyond it and its margin,
// whatever the scan's timing made of that shot. Only the first
// shot's settled landing (short, in view) tells the controller so: at the
// elevations beyond it the camera no longer sees the water start against
// the ground.
FiretrackConfig reach_config(control::BeyondReach beyond_reach) {
  FiretrackConfig config = sim_config();
  config.control.reach.beyond_reach = beyond_reach;
  return config;
}

const TransitionReport* find_transition(const IncidentReport& report, const std::string& reason,
                                        std::size_t from = 0) {
  for (std::size_t i = from; i < report.transitions.size(); ++i) {
    if (report.transitions[i].reason == reason) return &report.transitions[i];
  }
  return nullptr;
}

// "report": marked out of reach within 60 s of its first water, the water
// stopped on it, and the robot goes on to the next fire and puts it out.
TEST(HilReach, ReportMarksTheFireStopsItsWaterAndGoesOnToTheNext) {
  const IncidentRun result =
      run(reach_config(control::BeyondReach::report),
          scenario(kShortReachJet, fire_at(44.0, 44.0) + fire_at(-20.0, 25.0, "start_s = 30.0\n"),
                   240.0));
  const FireReport& far = result.report.fires.at(0);
  const FireReport& near = result.report.fires.at(1);
  ASSERT_TRUE(far.first_water_s) << result.log;
  EXPECT_TRUE(far.out_of_reach) << result.log;
  ASSERT_TRUE(far.out_of_reach_s) << result.log;
  std::printf("report: the far fire marked out of reach %.1f s after its first water\n",
              *far.out_of_reach_s - *far.first_water_s);
  EXPECT_LE(*far.out_of_reach_s - *far.first_water_s, 60.0) << result.log;
  EXPECT_FALSE(far.extinguished_s) << result.log;
  EXPECT_FALSE(near.out_of_reach) << result.log;
  // The water left the far fire: spray_track -> scan, then the next fire
  // was confirmed, sprayed and put out.
  const auto* left = find_transition(result.report, "fire_out_of_reach");
  ASSERT_NE(left, nullptr) << result.log;
  EXPECT_EQ(left->from, "spray_track") << result.log;
  EXPECT_EQ(left->to, "scan") << result.log;
  ASSERT_TRUE(near.extinguished_s) << result.log;
  ASSERT_TRUE(near.first_water_s) << result.log;
  EXPECT_GT(*near.first_water_s, *far.out_of_reach_s) << result.log;
  // Water released: the far fire's few seconds and the near fire's.
  EXPECT_LT(result.report.water_released_s, *far.out_of_reach_s - *far.first_water_s + 60.0)
      << result.log;
}

// "nearest": marked out of reach, and the water kept on, aimed at the
// nearest point the learned jet reaches. The camera cannot trace the water
// at that elevation (it starts against the sky), so the aim is the learned
// jet's extrapolation from the first shot: the world's own jet, breaking
// into droplets, reaches less far than that point-mass jet says, and the
// water lands about as far out as the first shot did (docs/reach.md).
// The controller here reports its aim at the nearest point as a spray
// pattern offset from the fire (a test seam): the harness must not take
// that off the landings, since it aims off the fire's true area. The
// honest controller reports no offset there, so its figures are the same.
TEST(HilReach, NearestKeepsTheWaterOnTheNearestPointReached) {
  const FiretrackConfig config = reach_config(control::BeyondReach::nearest);
  IncidentOptions options;
  options.reported_spray_offset = [&](const control::ControllerStatus& status) {
    if (!status.fire_out_of_reach || !status.target_m || !(status.target_m->norm() > 0.0))
      return status.spray_offset_m;
    const double nearest_range_m = status.jet.reach_m - config.control.reach.nearest_inside_m;
    return Eigen::Vector2d(status.target_m->normalized() * nearest_range_m - *status.target_m);
  };
  const IncidentRun result =
      run(config, scenario(kShortReachJet, fire_at(44.0, 44.0), 150.0), options);
  const FireReport& fire = result.report.fires.at(0);
  EXPECT_TRUE(fire.out_of_reach) << result.log;
  ASSERT_TRUE(fire.out_of_reach_s && fire.first_water_s) << result.log;
  EXPECT_LE(*fire.out_of_reach_s - *fire.first_water_s, 60.0) << result.log;
  EXPECT_EQ(find_transition(result.report, "fire_out_of_reach"), nullptr) << result.log;
  ASSERT_TRUE(fire.first_landing_error_m && fire.final_landing_error_m) << result.log;
  print_figures("nearest, fire (44, 44) beyond reach", result);
  // Never farther from the fire than the first shot fell; and no nearer
  // either: the water lands short, the reported offset is no excuse.
  EXPECT_LE(*fire.final_landing_error_m, *fire.first_landing_error_m + 1.5) << result.log;
  ASSERT_TRUE(fire.final_spray_offset_m && fire.final_offset_outside_share) << result.log;
  EXPECT_GE(*fire.final_spray_offset_m, 1.0) << "the seam reported no offset\n" << result.log;
  EXPECT_GE(*fire.final_landing_error_m, *fire.first_landing_error_m - 1.5) << result.log;
  EXPECT_EQ(*fire.final_offset_outside_share, 1.0) << result.log;
  // Most of the time after marking, the water flowed (only the open-loop
  // checks' looks close it).
  EXPECT_GT(result.report.water_released_s, 0.7 * (150.0 - 1.0 - *fire.out_of_reach_s))
      << result.log;
}

// Water that has not reached the fire after not_reached_warning_s: the
// warning in the status, BMS register 48 and the fault relay, while the
// water flows on and the controller stays out of fault. Jet learning off,
// the loop on the long jet stalls beyond the fire at its total bound (as
// before issue 17): a fire in reach whose water does not get there.
TEST(HilReach, WaterThatDoesNotReachTheFireRaisesAWarningAndFlowsOn) {
  FiretrackConfig config = sim_config();
  config.control.jet_learning.enabled = false;
  config.control.reach.not_reached_warning_s = 30.0;
  hil::SimBench bench(config, scenario(kLightStrongJet, fire_at(42.0, 42.0), 150.0));
  control::Controller& controller = bench.controller();
  const auto& relay = dynamic_cast<const sim::SimDigitalOut&>(bench.world().devices().fault_relay);
  std::optional<double> first_water_s;
  std::optional<double> warned_s;
  bool water_at_warning = false;
  bool relay_dropped = false;
  std::uint16_t warning_bits = 0;
  ASSERT_TRUE(bench.step_until([&] { return warned_s.has_value(); }, 120.0,
                               [&] {
                                 const control::ControllerStatus& status = controller.status();
                                 // The world's flow switch, as the controller's
                                 // confirmation of the water reads it.
                                 if (!first_water_s && bench.world().water().flow_switch)
                                   first_water_s = bench.world().now_s();
                                 EXPECT_FALSE(status.fire_out_of_reach);
                                 if (!status.water_not_reaching) {
                                   // Healthy and no warning: the relay is energised (active low).
                                   EXPECT_TRUE(relay.high);
                                   return;
                                 }
                                 warned_s = bench.world().now_s();
                                 water_at_warning = bench.world().water().valve_open;
                                 relay_dropped = !relay.high;
                                 bms::StatusSnapshot snapshot;
                                 bms::fill_status_snapshot(controller, {}, snapshot);
                                 warning_bits =
                                     bms::encode_status_registers(snapshot)[bms::reg::warnings];
                               }));
  ASSERT_TRUE(first_water_s);
  std::printf("the warning %.2f s after the first water\n", *warned_s - *first_water_s);
  EXPECT_GE(*warned_s - *first_water_s, 30.0);
  EXPECT_LE(*warned_s - *first_water_s, 30.0 + 1.0);
  EXPECT_NE(controller.state(), control::SupervisorState::fault);
  EXPECT_TRUE(water_at_warning);
  EXPECT_TRUE(relay_dropped);
  EXPECT_EQ(warning_bits, bms::kWarningWaterNotReaching);
  // The warning stops nothing: the water flows on, the warning stays.
  bench.step_until([] { return false; }, 20.0,
                   [&] {
                     EXPECT_TRUE(bench.world().water().valve_open);
                     EXPECT_TRUE(controller.status().water_not_reaching);
                     EXPECT_FALSE(relay.high);
                   });
  EXPECT_EQ(controller.state(), control::SupervisorState::spray_track);
}

}  // namespace
}  // namespace firetrack::app
