// Night (issue 18.4): the paper's (25, 25) fire with no light but its own.
// With an IR illuminator the controller switches it on while it looks for
// the landing, finds the landing in the lit view and puts the fire out;
// without one it falls back to flame-only tracking, which wets the fire
// with the aim the site learned by day. Judged by the world: its
// illuminator line, where its water fell, its fire.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/common/statistics.hpp"
#include "firetrack/control/aim_map.hpp"
#include "firetrack/control/light_mode.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"
#include "sim_bench.hpp"

namespace firetrack {
namespace {

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

app::FiretrackConfig sim_config(bool illuminator) {
  app::FiretrackConfig config = app::load_config(kSource / "config" / "sim.toml");
  config.control.illuminator.present = illuminator;
  return config;
}

sim::Scenario night_scenario() {
  return sim::load_scenario(kSource / "scenarios" / "night_25_25.toml");
}

bool spraying(control::SupervisorState state) {
  return state == control::SupervisorState::spray_track || state == control::SupervisorState::soak;
}

// What a night incident did, by the world and, where the controller found
// a landing, against the world's.
struct NightRun {
  bool fire_burning = true;
  // Cycles with the world's water landing while the controller sprayed,
  // and those with the illuminator lit among them.
  int spraying_cycles = 0;
  int lit_while_spraying = 0;
  // Cycles outside compensate, spray-track and soak with the illuminator lit.
  int lit_otherwise = 0;
  // The controller's landing point against the world's water, where it
  // had one (m).
  std::vector<double> found_landing_error_m;
  // The world's water against the fire, while it landed (m).
  std::vector<double> water_to_fire_m;
  std::vector<control::ViewMode> modes_while_spraying;
};

// What a day's incident at the site teaches: the aim map and the jet's
// shots, as the site's incidents and commissioning would.
struct DayLearning {
  control::AimMap map;
  std::vector<geometry::JetShot> jet_shots;
  harness::IncidentReport report;

  void teach(hil::SimBench& bench) const {
    bench.controller().aim_map() = map;
    bench.controller().jet_learning().restore(jet_shots);
  }
};

DayLearning learn_by_day(const app::FiretrackConfig& config, const sim::Scenario& day) {
  DayLearning learned{control::AimMap(config.control.aim_map), {}, {}};
  harness::IncidentOptions options;
  options.aim_map = &learned.map;
  options.jet_shots = &learned.jet_shots;
  learned.report = harness::run_incident(config, day, options);
  return learned;
}

NightRun run_night(hil::SimBench& bench, double limit_s) {
  NightRun run;
  sim::SimWorld& world = bench.world();
  const control::Controller& controller = bench.controller();
  const Eigen::Vector2d fire_m(world.scenario().fires.at(0).x_m, world.scenario().fires.at(0).y_m);
  bench.step_until(
      [&] { return !world.fires().at(0).burning; }, limit_s,
      [&] {
        const control::ControllerStatus& status = controller.status();
        const bool lit = world.illuminator_lit();
        if (!control::wants_landing_view(status.state)) {
          run.lit_otherwise += lit ? 1 : 0;
          return;
        }
        const sim::WaterTruth& water = world.water();
        if (!spraying(status.state) || !water.landing) return;
        ++run.spraying_cycles;
        run.lit_while_spraying += lit ? 1 : 0;
        run.modes_while_spraying.push_back(status.view_mode);
        run.water_to_fire_m.push_back((water.landing_m - fire_m).norm());
        if (status.landing_m) {
          run.found_landing_error_m.push_back((*status.landing_m - water.landing_m).norm());
        }
      });
  run.fire_burning = world.fires().at(0).burning;
  return run;
}

TEST(HilNight, WithAnIlluminatorTheLandingIsFoundInTheLitViewAndTheFireGoesOut) {
  hil::SimBench bench(sim_config(true), night_scenario());
  const NightRun run = run_night(bench, 115.0);
  ASSERT_GT(run.spraying_cycles, 50);
  // On at once while water lands, never while the view is not wanted.
  EXPECT_GE(run.lit_while_spraying, run.spraying_cycles - 2);
  EXPECT_EQ(run.lit_otherwise, 0);
  for (const control::ViewMode mode : run.modes_while_spraying) {
    ASSERT_EQ(mode, control::ViewMode::illuminated);
  }
  // The landing it found is where the world's water fell.
  ASSERT_GT(run.found_landing_error_m.size(), 20u);
  const double median_m = *median(run.found_landing_error_m);
  std::printf("night, illuminator: found landing against the world's, median %.3f m over %zu\n",
              median_m, run.found_landing_error_m.size());
  EXPECT_LE(median_m, 0.6);
  EXPECT_FALSE(run.fire_burning) << "the world's fire still burns";
  // Put out, soaked, the robot goes back to looking through the IR filter:
  // off in the same cycle.
  const control::Controller& controller = bench.controller();
  ASSERT_TRUE(bench.step_until(
      [&] { return !control::wants_landing_view(controller.status().state); }, 60.0));
  EXPECT_FALSE(bench.world().illuminator_lit()) << name(controller.status().state);
}

// Lit while it sprays; a fault's safe state, and the daemon's shutdown,
// switch it off at once, by the world's line.
hil::SimBench& spraying_lit(hil::SimBench& bench) {
  const control::Controller& controller = bench.controller();
  EXPECT_TRUE(bench.step_until(
      [&] {
        return controller.status().state == control::SupervisorState::spray_track &&
               bench.world().illuminator_lit();
      },
      60.0));
  return bench;
}

TEST(HilNight, AFaultSwitchesTheIlluminatorOffInTheSameCycle) {
  hil::SimBench bench(sim_config(true), night_scenario());
  ASSERT_TRUE(spraying_lit(bench).world().illuminator_lit());
  sim::ScenarioFault estop;
  estop.kind = sim::FaultKind::estop;
  bench.world().inject(estop);
  ASSERT_TRUE(bench.step_until(
      [&] { return bench.controller().status().state == control::SupervisorState::fault; }, 1.0));
  EXPECT_FALSE(bench.world().illuminator_lit());
  bench.step_until([] { return false; }, 2.0);
  EXPECT_FALSE(bench.world().illuminator_lit());
}

// The illuminator is an aid to the view, not a safety output: its output
// failing is no fault; the controller goes on as if it had none, and the
// water stays on. The world's failed line keeps its level (lit here), so
// the frames the controller judges afresh are lit: it finds the landing in
// the view as it is (daylight), never claiming the illuminator's help.
TEST(HilNight, AFailedIlluminatorIsNoFaultAndTheWaterStaysOn) {
  hil::SimBench bench(sim_config(true), night_scenario());
  ASSERT_TRUE(spraying_lit(bench).world().illuminator_lit());
  sim::ScenarioFault failed;
  failed.kind = sim::FaultKind::output_failed;
  failed.output = "illuminator";
  bench.world().inject(failed);
  const control::Controller& controller = bench.controller();
  bool faulted = false;
  bench.step_until(
      [] { return false; }, 5.0,
      [&] { faulted |= controller.status().state == control::SupervisorState::fault; });
  EXPECT_FALSE(faulted);
  EXPECT_NE(controller.status().view_mode, control::ViewMode::illuminated);
  EXPECT_TRUE(bench.world().illuminator_lit());
  EXPECT_FALSE(controller.status().illuminator_failed.empty());
  EXPECT_TRUE(bench.world().water().flowing);
}

TEST(HilNight, TheShutdownSwitchesTheIlluminatorOff) {
  hil::SimBench bench(sim_config(true), night_scenario());
  ASSERT_TRUE(spraying_lit(bench).world().illuminator_lit());
  bench.controller().shut_down();
  EXPECT_FALSE(bench.world().illuminator_lit());
  bench.controller().step();  // the cycles after a shutdown keep it off
  EXPECT_FALSE(bench.world().illuminator_lit());
}

TEST(HilNight, WithoutAnIlluminatorFlameOnlyTrackingStillWetsTheFire) {
  // By day first, at the same site: the closed loop teaches the jet and
  // the aim map, as the site's incidents and commissioning would.
  const app::FiretrackConfig config = sim_config(false);
  sim::Scenario day = night_scenario();
  day.light = sim::SceneLight::day;
  const DayLearning by_day = learn_by_day(config, day);
  ASSERT_EQ(by_day.report.outcome, "extinguished") << harness::to_json(by_day.report).dump(1);
  ASSERT_FALSE(by_day.map.empty());

  hil::SimBench bench(config, night_scenario());
  by_day.teach(bench);
  const NightRun run = run_night(bench, 115.0);
  ASSERT_GT(run.spraying_cycles, 50);
  EXPECT_EQ(run.lit_while_spraying + run.lit_otherwise, 0);  // it has none
  for (const control::ViewMode mode : run.modes_while_spraying) {
    ASSERT_EQ(mode, control::ViewMode::flame_only);
  }
  EXPECT_TRUE(run.found_landing_error_m.empty()) << "flame-only tracking measures no landing";
  const double median_m = *median(run.water_to_fire_m);
  std::printf("night, flame only: the world's water from the fire, median %.3f m over %zu\n",
              median_m, run.water_to_fire_m.size());
  EXPECT_LE(median_m, 0.5);
  EXPECT_FALSE(run.fire_burning) << "the world's fire still burns";
}

// Lit but blind: the paper's far test point (45, 45), 64 m away, where the
// illuminator's light is too weak for the landing to be found. The
// controller falls back to flame-only tracking with the illuminator kept
// on, and the aim a day's incident at the site taught wets the fire, by
// the world's water.
TEST(HilNight, LitButBlindFallsBackToFlameOnlyTrackingAndWetsTheFire) {
  const app::FiretrackConfig config = sim_config(true);
  sim::Scenario day = sim::load_scenario(kSource / "scenarios" / "paper_45_45.toml");
  const DayLearning by_day = learn_by_day(config, day);
  ASSERT_EQ(by_day.report.outcome, "extinguished") << harness::to_json(by_day.report).dump(1);

  sim::Scenario night = day;
  night.light = sim::SceneLight::night;
  hil::SimBench bench(config, night);
  by_day.teach(bench);
  const NightRun run = run_night(bench, 115.0);
  ASSERT_GT(run.spraying_cycles, 50);
  // Lit all the while it sprays, looking for the landing, finding none.
  EXPECT_GE(run.lit_while_spraying, run.spraying_cycles - 2);
  EXPECT_EQ(run.lit_otherwise, 0);
  EXPECT_TRUE(run.found_landing_error_m.empty());
  // Blind after blind_after_s beyond the flight: flame-only from then on.
  const auto flame_only = std::count(run.modes_while_spraying.begin(),
                                     run.modes_while_spraying.end(), control::ViewMode::flame_only);
  EXPECT_GT(flame_only, static_cast<long>(run.modes_while_spraying.size()) / 2);
  const double median_m = *median(run.water_to_fire_m);
  std::printf(
      "night, lit but blind at 64 m: the world's water from the fire, median %.3f m over "
      "%zu, flame-only %ld cycles\n",
      median_m, run.water_to_fire_m.size(), static_cast<long>(flame_only));
  // The learned aim's accuracy at 64 m (0.67 m measured), the blind phase
  // before the fallback included.
  EXPECT_LE(median_m, 0.75);
  EXPECT_FALSE(run.fire_burning) << "the world's fire still burns";
}

// Not night by the scenario but by the frames: the same incident by day
// with an illuminator never switches it on.
TEST(HilNight, ByDayTheIlluminatorStaysOff) {
  sim::Scenario day = night_scenario();
  day.light = sim::SceneLight::day;
  hil::SimBench bench(sim_config(true), day);
  const NightRun run = run_night(bench, 115.0);
  ASSERT_GT(run.spraying_cycles, 50);
  EXPECT_EQ(run.lit_while_spraying + run.lit_otherwise, 0);
  for (const control::ViewMode mode : run.modes_while_spraying) {
    ASSERT_EQ(mode, control::ViewMode::daylight);
  }
  EXPECT_FALSE(run.fire_burning);
}

}  // namespace
}  // namespace firetrack
