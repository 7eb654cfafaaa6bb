// The test-shot sequence of maintenance mode through the real controller
// against the simulated world: where each shot lands, what the alarm, a
// fault and leaving maintenance do to it, and what the aim map learns.

#include "firetrack/control/test_shots.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/app/wiring/device_factory.hpp"
#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/control/controller.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "sim_bench.hpp"

namespace firetrack::app {
namespace {

using namespace harness;  // run_incident and its report

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);
constexpr double kAzimuthDeg = 45.0;

// The supply at 0.7 MPa against the 0.8 MPa the compensation was fitted
// for (as scenarios/wrong_pressure.toml), no alarm unless asked.
std::string scenario_text(const std::string& extra = {}) {
  return "duration_s = 600.0\n[water]\npressure_mpa = 0.7\n" + extra;
}

// Joint 2 commands that the model says land at these ranges, at kAzimuthDeg.
std::vector<double> elevations_for(const FiretrackConfig& config,
                                   const std::vector<double>& ranges_m) {
  const GeometryModel model(config);
  std::vector<double> elevations;
  const double azimuth_rad = kAzimuthDeg * M_PI / 180.0;
  for (const double range_m : ranges_m) {
    const Eigen::Vector2d ground(range_m * std::cos(azimuth_rad), range_m * std::sin(azimuth_rad));
    elevations.push_back(model.aim_solver.aim(ground, kAzimuthDeg).command.theta2_deg);
  }
  return elevations;
}

FiretrackConfig test_shot_config(const std::vector<double>& ranges_m = {20.0, 30.0, 40.0}) {
  FiretrackConfig config = load_config(kSource / "config" / "sim.toml");
  config.control.test_shots.enabled = true;
  config.control.test_shots.azimuths_deg = {kAzimuthDeg};
  config.control.test_shots.elevations_deg = elevations_for(config, ranges_m);
  return config;
}

// The controller on the simulated world, put in maintenance.
class Bench : public hil::SimBench {
 public:
  Bench(FiretrackConfig config, const std::string& scenario)
      : SimBench(std::move(config), sim::parse_scenario(scenario, "test_shots_test")) {
    controller().request_maintenance(true);
    step_until([&] { return controller().state() == control::SupervisorState::maintenance; }, 1.0);
  }
};

bool running(const control::Controller& controller) {
  return controller.test_shots().phase == control::TestShotPhase::running;
}

// The world's valve: its line as the controller last wrote it, taken at the
// world's next device step, so a cycle after the write.
bool valve_open(hil::SimBench& bench) { return bench.world().water().valve_open; }

// One more cycle, so that the outputs the last one wrote have reached the
// world.
void let_outputs_act(hil::SimBench& bench) { bench.controller().step(); }

// Every shot's settled landing point is where the simulated water truly
// landed, and the aim map has learned from each.
TEST(HilTestShots, RecordEveryShotsSettledLandingPoint) {
  Bench bench(test_shot_config(), scenario_text());
  control::Controller& controller = bench.controller();
  ASSERT_TRUE(controller.aim_map().empty());
  controller.request_test_shots();
  std::vector<Eigen::Vector2d> truth_at_record;
  std::size_t recorded = 0;
  const bool ended =
      bench.step_until([&] { return !running(controller); }, 300.0,
                       [&] {
                         if (controller.test_shots().shots.size() > recorded) {
                           ++recorded;
                           // The valve closed this cycle; the world still shows the steady
                           // jet. Its footprint's centroid: the settled landing point is an
                           // average, the turbulence's wander of the moment is not in it.
                           truth_at_record.push_back(bench.world().water().footprint_centroid_m);
                         }
                         EXPECT_EQ(controller.state(), control::SupervisorState::maintenance);
                       });
  ASSERT_TRUE(ended);
  const control::TestShotRun& run = controller.test_shots();
  EXPECT_EQ(run.phase, control::TestShotPhase::complete) << run.abort_reason;
  EXPECT_EQ(run.run, 1u);
  ASSERT_EQ(run.planned, 3u);
  ASSERT_EQ(run.shots.size(), 3u);
  for (std::size_t i = 0; i < run.shots.size(); ++i) {
    const control::TestShotResult& shot = run.shots[i];
    EXPECT_NEAR(shot.command.theta1_deg, kAzimuthDeg, 1e-9);
    EXPECT_NEAR(shot.command.theta2_deg, bench.config().control.test_shots.elevations_deg[i], 1e-9);
    ASSERT_TRUE(shot.landing_m) << "shot " << i + 1;
    const double error_m = (*shot.landing_m - truth_at_record[i]).norm();
    std::printf("test shot %zu: range %.2f m, landing point %.3f m from the truth\n", i + 1,
                shot.landing_m->norm(), error_m);
    EXPECT_LT(error_m, 0.5) << "shot " << i + 1;
  }
  // The world's jet at 0.7 MPa is not the model the elevations were worked
  // out with (for 40 m at 0.8 MPa): the shot measures where it really lands.
  EXPECT_GT(std::abs(run.shots.back().landing_m->norm() - 40.0), 0.5);
  EXPECT_FALSE(controller.aim_map().empty());
  let_outputs_act(bench);
  EXPECT_FALSE(valve_open(bench));
  EXPECT_FALSE(bench.world().water().pump_on);
}

// Each shot keeps the valve open for the configured time, whether its
// landing settled early or not: a known amount of water per shot, timed by
// the world's valve.
TEST(HilTestShots, TheValveStaysOpenForTheConfiguredTimePerShot) {
  for (const double spray_s : {7.5, 14.0}) {
    FiretrackConfig config = test_shot_config({25.0, 35.0});
    config.control.test_shots.spray_s = spray_s;
    Bench bench(config, scenario_text());
    control::Controller& controller = bench.controller();
    controller.request_test_shots();
    std::vector<double> open_s;
    std::optional<double> opened_at_s;
    const double cycle_s = 1.0 / bench.config().control.frame_rate_hz;
    const bool ended =
        bench.step_until([&] { return !running(controller) && !valve_open(bench); }, 300.0,
                         [&] {
                           const bool open = valve_open(bench);
                           if (open && !opened_at_s) opened_at_s = bench.world().now_s();
                           if (!open && opened_at_s) {
                             open_s.push_back(bench.world().now_s() - *opened_at_s);
                             opened_at_s.reset();
                           }
                         });
    ASSERT_TRUE(ended);
    EXPECT_EQ(controller.test_shots().phase, control::TestShotPhase::complete);
    ASSERT_EQ(open_s.size(), 2u) << spray_s;
    for (const double seconds : open_s) EXPECT_NEAR(seconds, spray_s, 1.5 * cycle_s) << spray_s;
    // Both lengths leave time for the landing to settle.
    for (const auto& shot : controller.test_shots().shots) EXPECT_TRUE(shot.landing_m) << spray_s;
  }
}

// The map the shots taught moves an incident's first shot: on the same
// wrong pressure, the first shot at a fire in the shots' area lands closer
// than without it.
TEST(HilTestShots, TheShotsTeachTheAimMapForTheFirstShot) {
  FiretrackConfig config = test_shot_config({30.0, 35.0, 40.0, 45.0, 50.0});
  Bench bench(config, scenario_text());
  bench.controller().request_test_shots();
  ASSERT_TRUE(bench.step_until([&] { return !running(bench.controller()); }, 400.0));
  ASSERT_EQ(bench.controller().test_shots().phase, control::TestShotPhase::complete);
  control::AimMap map = bench.controller().aim_map();
  ASSERT_FALSE(map.empty());
  // The map is relative to the jet the shots taught: both go on.
  std::vector<geometry::JetShot> jet_shots = bench.controller().jet_learning().shots();
  ASSERT_EQ(jet_shots.size(), 5u);

  const sim::Scenario incident = sim::load_scenario(kSource / "scenarios" / "wrong_pressure.toml");
  const IncidentReport without = run_incident(config, incident);
  IncidentOptions options;
  options.aim_map = &map;
  options.jet_shots = &jet_shots;
  const IncidentReport with = run_incident(config, incident, options);
  ASSERT_EQ(without.fires.size(), 1u);
  ASSERT_TRUE(without.fires[0].first_landing_error_m) << to_json(without).dump(1);
  ASSERT_TRUE(with.fires[0].first_landing_error_m) << to_json(with).dump(1);
  std::printf("first-shot landing error: %.3f m without the test shots' map, %.3f m with it\n",
              *without.fires[0].first_landing_error_m, *with.fires[0].first_landing_error_m);
  EXPECT_LE(*with.fires[0].first_landing_error_m, 0.5 * *without.fires[0].first_landing_error_m);
  EXPECT_EQ(with.outcome, "extinguished");
}

// The fire alarm stops the sequence in the cycle it is seen, before any
// debounce, with the water off; the robot stays in maintenance as asked.
TEST(HilTestShots, TheFireAlarmAbortsTheSequenceAtOnce) {
  Bench bench(test_shot_config(), scenario_text("[alarm]\nat_s = 12.0\n"));
  control::Controller& controller = bench.controller();
  controller.request_test_shots();
  bool water_seen = false;
  ASSERT_TRUE(bench.step_until([&] { return !running(controller); }, 60.0,
                               [&] { water_seen |= valve_open(bench); }));
  ASSERT_TRUE(water_seen) << "the alarm came before the first shot: move it later";
  const control::TestShotRun& run = controller.test_shots();
  EXPECT_EQ(run.phase, control::TestShotPhase::aborted);
  EXPECT_EQ(run.abort_reason, "the fire alarm was raised");
  const double frame_period_s = 1.0 / bench.config().control.frame_rate_hz;
  EXPECT_GE(bench.world().now_s(), 12.0);
  EXPECT_LE(bench.world().now_s(), 12.0 + 2.0 * frame_period_s);
  let_outputs_act(bench);
  EXPECT_FALSE(valve_open(bench));
  EXPECT_FALSE(bench.world().water().pump_on);
  EXPECT_EQ(controller.state(), control::SupervisorState::maintenance);

  // Asked again while the alarm lasts: refused, no water.
  controller.request_test_shots();
  bench.step_until([] { return false; }, 2.0, [&] { EXPECT_FALSE(valve_open(bench)); });
  EXPECT_EQ(controller.test_shots().run, 2u);
  EXPECT_EQ(controller.test_shots().phase, control::TestShotPhase::aborted);
  EXPECT_EQ(controller.test_shots().abort_reason, "refused: the fire alarm is active");
}

TEST(HilTestShots, RefusedWhenNotEnabled) {
  FiretrackConfig config = test_shot_config();
  config.control.test_shots.enabled = false;
  Bench bench(config, scenario_text());
  bench.controller().request_test_shots();
  bench.step_until([] { return false; }, 3.0, [&] { EXPECT_FALSE(valve_open(bench)); });
  EXPECT_EQ(bench.controller().test_shots().phase, control::TestShotPhase::aborted);
  EXPECT_NE(bench.controller().test_shots().abort_reason.find("not enabled"), std::string::npos);
}

// Outside maintenance the request lapses: idle fires no test water.
TEST(HilTestShots, IgnoredOutsideMaintenance) {
  Bench bench(test_shot_config(), scenario_text());
  control::Controller& controller = bench.controller();
  controller.request_maintenance(false);
  ASSERT_TRUE(
      bench.step_until([&] { return controller.state() == control::SupervisorState::idle; }, 1.0));
  controller.request_test_shots();
  bench.step_until([] { return false; }, 3.0, [&] { EXPECT_FALSE(valve_open(bench)); });
  EXPECT_EQ(controller.test_shots().phase, control::TestShotPhase::none);
  // And it is not kept for later: maintenance again starts nothing.
  controller.request_maintenance(true);
  bench.step_until([] { return false; }, 3.0, [&] { EXPECT_FALSE(valve_open(bench)); });
  EXPECT_EQ(controller.test_shots().phase, control::TestShotPhase::none);
}

TEST(HilTestShots, LeavingMaintenanceAbortsWithTheWaterOff) {
  Bench bench(test_shot_config(), scenario_text());
  control::Controller& controller = bench.controller();
  controller.request_test_shots();
  ASSERT_TRUE(bench.step_until([&] { return valve_open(bench); }, 30.0));
  controller.request_maintenance(false);
  controller.step();
  EXPECT_EQ(controller.state(), control::SupervisorState::idle);
  let_outputs_act(bench);
  EXPECT_FALSE(valve_open(bench));
  EXPECT_FALSE(bench.world().water().pump_on);
  EXPECT_EQ(controller.test_shots().phase, control::TestShotPhase::aborted);
  EXPECT_EQ(controller.test_shots().abort_reason, "maintenance_ended");
}

// A fault during a shot ends the sequence in the safe state, even one
// configured fail-operational: test water is never kept on.
TEST(HilTestShots, AFaultAbortsAndTestWaterIsNeverKept) {
  FiretrackConfig config = test_shot_config();
  config.control.faults.safe_state[control::TransitionReason::camera_stall] =
      control::SafeState::keep_water;
  Bench bench(config, scenario_text("[[fault]]\nkind = \"camera_stall\"\nat_s = 8.0\n"));
  control::Controller& controller = bench.controller();
  controller.request_test_shots();
  bool water_on_before_fault = false;
  ASSERT_TRUE(bench.step_until([&] { return !running(controller); }, 60.0,
                               [&] {
                                 if (bench.world().faults().empty()) {
                                   water_on_before_fault = bench.world().water().flowing;
                                 }
                               }));
  // The stall must strike with the world's test water flowing (else move it).
  ASSERT_TRUE(water_on_before_fault);
  EXPECT_EQ(controller.state(), control::SupervisorState::fault);
  EXPECT_EQ(controller.test_shots().phase, control::TestShotPhase::aborted);
  EXPECT_EQ(controller.test_shots().abort_reason.rfind("camera_stall", 0), 0u)
      << controller.test_shots().abort_reason;
  // Not kept: the world's valve closed at once and for good (kept water
  // would flow for [control.faults] fail_operational_max_s).
  let_outputs_act(bench);
  bench.step_until([] { return false; }, 3.0,
                   [&] {
                     EXPECT_FALSE(valve_open(bench));
                     EXPECT_FALSE(bench.world().water().pump_on);
                   });
}

// No water at the nozzle: the same fault as in an incident, for the panel.
TEST(HilTestShots, NoWaterIsAFault) {
  Bench bench(test_shot_config(), scenario_text("[[fault]]\nkind = \"flow_lost\"\nat_s = 0.0\n"));
  control::Controller& controller = bench.controller();
  controller.request_test_shots();
  ASSERT_TRUE(bench.step_until([&] { return !running(controller); }, 60.0));
  EXPECT_EQ(controller.state(), control::SupervisorState::fault);
  EXPECT_EQ(controller.status().fault, control::TransitionReason::no_water_flow);
  EXPECT_EQ(controller.test_shots().abort_reason.rfind("no_water_flow", 0), 0u)
      << controller.test_shots().abort_reason;
  let_outputs_act(bench);
  EXPECT_FALSE(valve_open(bench));
  EXPECT_FALSE(bench.world().water().pump_on);
}

// A reset of the aim map is taken in maintenance only.
TEST(HilTestShots, TheAimMapResetsInMaintenanceOnly) {
  Bench bench(test_shot_config(), scenario_text());
  control::Controller& controller = bench.controller();
  controller.aim_map().restore({{22, 7, 0.5, 1.0, 2}});
  controller.request_maintenance(false);
  ASSERT_TRUE(
      bench.step_until([&] { return controller.state() == control::SupervisorState::idle; }, 1.0));
  controller.request_aim_map_reset();
  controller.step();
  EXPECT_FALSE(controller.aim_map().empty());
  controller.request_maintenance(true);
  controller.step();
  ASSERT_EQ(controller.state(), control::SupervisorState::maintenance);
  const auto revision = controller.aim_map().revision();
  controller.request_aim_map_reset();
  controller.step();
  EXPECT_TRUE(controller.aim_map().empty());
  EXPECT_NE(controller.aim_map().revision(), revision);
}

}  // namespace
}  // namespace firetrack::app
