// A trial's world: every draw within its distribution and set where the
// table says (a factor times the controller's model), the fire uniform over
// the monitoring area and within the world's jet's reach, the same world for
// the same trial however it is reached, and a different one for another.

#include "firetrack/campaign/trial_draw.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "firetrack/campaign/world_reach.hpp"

namespace {

using firetrack::campaign::Distributions;
using firetrack::campaign::draw_trial;
using firetrack::campaign::TrialDraw;
using firetrack::campaign::Uniform;
using firetrack::sim::scenario_toml;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

const firetrack::app::FiretrackConfig& sim_config() {
  static const firetrack::app::FiretrackConfig config =
      firetrack::app::load_config(kSource / "config" / "sim.toml");
  return config;
}

// Each distribution of the defaults by its key, as the test reads them.
std::map<std::string, Uniform> ranges(const Distributions& d) {
  return {{"fire.diameter_m", d.fire.diameter_m},
          {"wind.speed_mps", d.wind.speed_mps},
          {"wind.direction_deg", d.wind.direction_deg},
          {"wind.turbulence_intensity", d.wind.turbulence_intensity},
          {"wind.calm_gust_mps", d.wind.calm_gust_mps},
          {"wind.gust_period_s", d.wind.gust_period_s},
          {"jet.drag_factor", d.jet.drag_factor},
          {"jet.velocity_coefficient", d.jet.velocity_coefficient},
          {"jet.pressure_factor", d.jet.pressure_factor},
          {"jet.misalignment_deg", d.jet.misalignment_deg},
          {"jet.misalignment_direction_deg", d.jet.misalignment_direction_deg},
          {"jet.valve_stroke_s", d.jet.valve_stroke_s},
          {"installation.joint_zero_error_deg", d.installation.joint_zero_error_deg},
          {"installation.mount_error_deg", d.installation.mount_error_deg},
          {"installation.backlash_deg", d.installation.backlash_deg},
          {"camera.latency_ms", d.camera.latency_ms},
          {"camera.distortion_k1", d.camera.distortion_k1},
          {"camera.distortion_k2", d.camera.distortion_k2},
          {"camera.distortion_p", d.camera.distortion_p}};
}

bool within(double value, const Uniform& range) {
  return value >= range.low && value <= range.high;
}

class TrialDrawTest : public ::testing::Test {
 protected:
  static const std::vector<TrialDraw>& draws() {
    static const std::vector<TrialDraw> drawn = [] {
      std::vector<TrialDraw> made;
      for (std::size_t index = 0; index < 6; ++index) {
        made.push_back(draw_trial(Distributions{}, sim_config(), 3, index));
      }
      return made;
    }();
    return drawn;
  }
};

TEST_F(TrialDrawTest, EveryDrawIsWithinItsDistribution) {
  const std::map<std::string, Uniform> expected = ranges(Distributions{});
  for (const TrialDraw& draw : draws()) {
    // Every distribution of the file is drawn, the joint and mount errors
    // once per joint and angle.
    EXPECT_EQ(draw.values.size(), expected.size() + 4) << draw.index;
    for (const auto& value : draw.values) {
      ASSERT_TRUE(expected.contains(value.distribution)) << value.distribution;
      EXPECT_TRUE(within(value.drawn, expected.at(value.distribution)))
          << value.distribution << " = " << value.drawn;
    }
  }
}

TEST_F(TrialDrawTest, TheScenarioHoldsTheDrawsAgainstTheConfiguredModel) {
  const Distributions defaults;
  const auto& model = sim_config().jet;
  for (const TrialDraw& draw : draws()) {
    const firetrack::sim::Scenario& world = draw.scenario;
    EXPECT_TRUE(within(world.water.drag_scale, defaults.jet.drag_factor));
    EXPECT_TRUE(
        within(world.water.pressure_mpa / model.pressure_mpa, defaults.jet.pressure_factor));
    EXPECT_TRUE(within(world.water.nozzle_velocity_coefficient, defaults.jet.velocity_coefficient));
    EXPECT_LE(std::hypot(world.wind.mean_mps[0], world.wind.mean_mps[1]), 8.0 + 1e-6);
    const double speed_mps = std::hypot(world.wind.mean_mps[0], world.wind.mean_mps[1]);
    EXPECT_LE(world.wind.gust_mps, std::max(defaults.wind.turbulence_intensity.high * speed_mps,
                                            defaults.wind.calm_gust_mps.high) +
                                       1e-6);
    EXPECT_GE(world.wind.gust_mps, defaults.wind.calm_gust_mps.low - 1e-6);
    EXPECT_TRUE(within(world.wind.gust_time_s, defaults.wind.gust_period_s));
    EXPECT_LE(std::hypot(world.water.misalignment_deg[0], world.water.misalignment_deg[1]),
              defaults.jet.misalignment_deg.high + 1e-6);
    EXPECT_TRUE(within(world.supply.valve_stroke_s, defaults.jet.valve_stroke_s));
    EXPECT_TRUE(
        within(world.robot.theta1_zero_error_deg, defaults.installation.joint_zero_error_deg));
    EXPECT_TRUE(
        within(world.robot.theta2_zero_error_deg, defaults.installation.joint_zero_error_deg));
    for (const double error : world.camera.mount_error_deg) {
      EXPECT_TRUE(within(error, defaults.installation.mount_error_deg));
    }
    EXPECT_TRUE(within(world.camera.latency_ms, defaults.camera.latency_ms));
    EXPECT_LE(std::abs(world.camera.distortion[0]), 0.01 + 1e-12);
    EXPECT_EQ(world.camera.distortion[4], 0.0);
    // The world as the controller believes it, apart from the draws.
    EXPECT_EQ(world.robot.height_m, sim_config().robot.height_m);
    EXPECT_EQ(world.camera.width, sim_config().camera.width_px);
    EXPECT_NEAR(world.camera.hfov_deg, 59.8, 0.05);
    ASSERT_EQ(world.alarms.size(), 1u);
    EXPECT_EQ(world.alarms[0].at_s, defaults.trial.alarm_at_s);
    EXPECT_EQ(world.duration_s, defaults.trial.duration_s);
    EXPECT_EQ(world.seed, draw.seed);
    ASSERT_EQ(world.fires.size(), 1u);
    EXPECT_TRUE(within(world.fires[0].diameter_m, defaults.fire.diameter_m));
  }
}

// Gusts follow the mean wind (docs/simulator.md, "The gusts and their
// sources"): the intensity times the speed, and at least the calm air's;
// never metres a second of gusts on a breath of mean wind.
TEST(TrialDraw, GustsAreTheTurbulenceIntensityTimesTheMeanWindAndAtLeastTheCalmAirs) {
  for (std::size_t index = 0; index < 12; ++index) {
    const TrialDraw draw = draw_trial(Distributions{}, sim_config(), 1, index);
    double intensity = -1.0;
    double calm_mps = -1.0;
    for (const auto& value : draw.values) {
      if (value.distribution == "wind.turbulence_intensity") intensity = value.drawn;
      if (value.distribution == "wind.calm_gust_mps") calm_mps = value.drawn;
    }
    ASSERT_GE(intensity, 0.1);
    ASSERT_GE(calm_mps, 0.3);
    const auto& wind = draw.scenario.wind;
    const double speed_mps = std::hypot(wind.mean_mps[0], wind.mean_mps[1]);
    EXPECT_NEAR(wind.gust_mps, std::max(intensity * speed_mps, calm_mps), 1e-6) << index;
    EXPECT_LE(wind.gust_mps, std::max(0.4 * speed_mps, 0.6) + 1e-6) << index;
  }
  // The campaign of the old draw's trials 7 and 17 (seed 1): light mean
  // winds, which drew gusts of 2.2 and 2.7 m/s, now gust as light air does.
  for (const std::size_t index : {7u, 17u}) {
    const TrialDraw draw = draw_trial(Distributions{}, sim_config(), 1, index);
    EXPECT_LE(draw.scenario.wind.gust_mps, 0.6 + 1e-6) << index;
  }
}

TEST_F(TrialDrawTest, TheFireIsInsideTheMonitoringAreaAndWithinTheWorldsReach) {
  const double radius_m = sim_config().limits.monitoring_radius_m;
  for (const TrialDraw& draw : draws()) {
    const auto& fire = draw.scenario.fires[0];
    const double range_m = std::hypot(fire.x_m, fire.y_m);
    EXPECT_NEAR(range_m, draw.fire.range_m, 1e-6);
    EXPECT_LE(range_m, radius_m);
    ASSERT_TRUE(draw.fire.within_reach) << draw.index;
    EXPECT_LE(range_m, Distributions{}.fire.reach_share * draw.fire.reach_m);
    // The reach recorded is the world's, measured again.
    const auto reach =
        firetrack::campaign::measure_reach_m(draw.scenario, sim_config(), draw.fire.azimuth_deg);
    ASSERT_TRUE(reach.has_value());
    EXPECT_NEAR(*reach, draw.fire.reach_m, 1e-9);
  }
}

TEST_F(TrialDrawTest, ATrialDrawsTheSameWorldAloneAsInItsCampaign) {
  const TrialDraw alone = draw_trial(Distributions{}, sim_config(), 3, 4);
  EXPECT_EQ(alone.seed, draws()[4].seed);
  EXPECT_EQ(scenario_toml(alone.scenario), scenario_toml(draws()[4].scenario));
  EXPECT_EQ(firetrack::campaign::to_json(alone), firetrack::campaign::to_json(draws()[4]));
}

TEST_F(TrialDrawTest, AnotherTrialOrCampaignDrawsAnotherWorld) {
  for (std::size_t i = 1; i < draws().size(); ++i) {
    EXPECT_NE(draws()[i].scenario.water.drag_scale, draws()[0].scenario.water.drag_scale);
    EXPECT_NE(draws()[i].scenario.fires[0].x_m, draws()[0].scenario.fires[0].x_m);
  }
  const TrialDraw other = draw_trial(Distributions{}, sim_config(), 4, 0);
  EXPECT_NE(other.seed, draws()[0].seed);
  EXPECT_NE(other.scenario.water.pressure_mpa, draws()[0].scenario.water.pressure_mpa);
}

TEST_F(TrialDrawTest, TheFileWrittenReadsBackAsTheWorldDrawn) {
  for (const TrialDraw& draw : draws()) {
    const std::string written = scenario_toml(draw.scenario);
    const firetrack::sim::Scenario read = firetrack::sim::parse_scenario(written, "trial.toml");
    EXPECT_EQ(scenario_toml(read), written);
    // Bit for bit: the draws are rounded to what the file holds.
    EXPECT_EQ(read.water.drag_scale, draw.scenario.water.drag_scale);
    EXPECT_EQ(read.wind.mean_mps, draw.scenario.wind.mean_mps);
    EXPECT_EQ(read.water.misalignment_deg, draw.scenario.water.misalignment_deg);
    EXPECT_EQ(read.fires[0].x_m, draw.scenario.fires[0].x_m);
    EXPECT_EQ(read.camera.distortion, draw.scenario.camera.distortion);
    EXPECT_EQ(read.seed, draw.seed);
  }
}

TEST(TrialDraw, AFixedDistributionFixesItsValueAsAFactorOfTheModel) {
  Distributions fixed;
  fixed.jet.drag_factor = {2.0, 2.0};
  fixed.jet.pressure_factor = {1.25, 1.25};
  fixed.camera.latency_ms = {75.0, 75.0};
  fixed.wind.speed_mps = {3.0, 3.0};
  fixed.wind.direction_deg = {90.0, 90.0};
  const TrialDraw draw = draw_trial(fixed, sim_config(), 11, 2);
  EXPECT_DOUBLE_EQ(draw.scenario.water.drag_scale, 2.0);
  EXPECT_DOUBLE_EQ(draw.scenario.water.pressure_mpa, 1.25 * sim_config().jet.pressure_mpa);
  EXPECT_EQ(draw.scenario.camera.latency_ms, 75.0);
  EXPECT_NEAR(draw.scenario.wind.mean_mps[0], 0.0, 1e-9);
  EXPECT_NEAR(draw.scenario.wind.mean_mps[1], 3.0, 1e-9);
}

// The world has a key for every distribution now: none is pending, and a
// misalignment drawn as size and direction becomes the jet's [right, up].
TEST(TrialDraw, EveryDistributionIsAppliedToTheWorld) {
  const TrialDraw draw = draw_trial(Distributions{}, sim_config(), 1, 0);
  const std::vector<std::string> pending = firetrack::campaign::not_yet_applied();
  EXPECT_TRUE(pending.empty());
  Distributions fixed;
  fixed.jet.misalignment_deg = {0.8, 0.8};
  fixed.jet.misalignment_direction_deg = {90.0, 90.0};
  fixed.jet.valve_stroke_s = {2.5, 2.5};
  const TrialDraw misaligned = draw_trial(fixed, sim_config(), 11, 2);
  EXPECT_NEAR(misaligned.scenario.water.misalignment_deg[0], 0.0, 1e-9);
  EXPECT_NEAR(misaligned.scenario.water.misalignment_deg[1], 0.8, 1e-9);
  EXPECT_THAT(scenario_toml(misaligned.scenario), testing::HasSubstr("valve_stroke_s = 2.5"));
  std::size_t unapplied = 0;
  for (const auto& value : draw.values) {
    if (value.applied) continue;
    ++unapplied;
    EXPECT_THAT(pending, testing::Contains(value.distribution + " -> " + value.sets));
  }
  EXPECT_EQ(unapplied, pending.size());
  std::size_t marked = 0;
  const nlohmann::json json = firetrack::campaign::to_json(draw);
  for (const auto& parameter : json.at("parameters")) {
    marked += parameter.value("not_yet_applied", false) ? 1 : 0;
  }
  EXPECT_EQ(marked, pending.size());
}

// The reach is the world's own: more pressure carries farther, and so does
// a wind behind the jet against one in its face.
TEST(WorldReach, MorePressureAndATailwindReachFarther) {
  firetrack::sim::Scenario world;
  world.robot.height_m = sim_config().robot.height_m;
  const double calm_m =
      firetrack::campaign::measure_reach_m(world, sim_config(), 0.0).value_or(0.0);
  EXPECT_GT(calm_m, 30.0);
  world.water.pressure_mpa *= 1.3;
  EXPECT_GT(firetrack::campaign::measure_reach_m(world, sim_config(), 0.0).value_or(0.0),
            calm_m + 1.0);
  world.water.pressure_mpa /= 1.3;
  world.wind.mean_mps = {5.0, 0.0};
  const double tail_m =
      firetrack::campaign::measure_reach_m(world, sim_config(), 0.0).value_or(0.0);
  const double head_m =
      firetrack::campaign::measure_reach_m(world, sim_config(), 180.0).value_or(0.0);
  EXPECT_GT(tail_m, calm_m + 1.0);
  EXPECT_LT(head_m, calm_m - 1.0);
}

// The reach is the mean wind's: gusts carry the water farther for a moment
// and shorter for another, and the farthest landing of a sweep through them
// would be the strongest tailwind gust's. Worlds that differ only in their
// gusts reach as far.
TEST(WorldReach, IsTheMeanWindsWhateverTheGusts) {
  firetrack::sim::Scenario world;
  world.robot.height_m = sim_config().robot.height_m;
  world.wind.mean_mps = {2.0, 0.0};
  world.wind.gust_mps = 0.0;
  const double steady_m =
      firetrack::campaign::measure_reach_m(world, sim_config(), 0.0).value_or(0.0);
  EXPECT_GT(steady_m, 30.0);
  world.wind.gust_mps = 2.0;
  world.wind.gust_time_s = 2.0;
  const double gusty_m =
      firetrack::campaign::measure_reach_m(world, sim_config(), 0.0).value_or(0.0);
  EXPECT_NEAR(gusty_m, steady_m, 0.2);
}

}  // namespace
