// What the water leaves: the wet ground, which stays darker long after the
// water has gone and dries at the scenario's rate, and the steam and smoke
// that rise off flames the water falls on, downwind, only while it does.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "physics/steam_plume.hpp"
#include "physics/wet_ground.hpp"
#include "render/render_fixture.hpp"
#include "sim_test_world.hpp"

namespace firetrack::sim {
namespace {

constexpr double kTwoHoursS = 7200.0;

physics::WaterFootprint splash_at(const Eigen::Vector2d& centre_m, double flow_lpm = 1850.0) {
  physics::WaterFootprint water;
  water.landing = true;
  water.centre_m = centre_m;
  water.radius_m = 1.0;
  water.flow_lpm = flow_lpm;
  return water;
}

TEST(WetGround, TheGroundUnderTheWaterHoldsItsShareAndDriesAtTheScenarioRate) {
  ScenarioGround ground;  // 1 mm held, 0.5 mm/h drying
  physics::WetGround wet(ground);
  const Eigen::Vector2d centre(10.0, 0.0);
  for (int step = 1; step <= 50; ++step) wet.add(splash_at(centre), 0.02 * step, 0.02);
  // 590 mm/min falls for 1 s: the surface keeps what it holds, the rest runs off.
  EXPECT_DOUBLE_EQ(wet.water_mm(centre, 1.0), ground.water_held_mm);
  EXPECT_DOUBLE_EQ(wet.wetness(centre, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(wet.water_mm({12.5, 0.0}, 1.0), 0.0);
  // Half an hour on: 0.25 mm dried, still dark.
  EXPECT_NEAR(wet.water_mm(centre, 1.0 + 1800.0), 0.75, 1e-9);
  EXPECT_DOUBLE_EQ(wet.wetness(centre, 1.0 + 1800.0), 1.0);
  // Below the film it lightens in proportion: 0.05 mm left at 1.9 h.
  EXPECT_NEAR(wet.wetness(centre, 1.0 + 1.9 * 3600.0), 0.5, 1e-6);
  EXPECT_DOUBLE_EQ(wet.wetness(centre, 1.0 + kTwoHoursS), 0.0);
}

TEST(WetGround, ALittleWaterIsALittleWetAndMoreWaterTopsItUp) {
  ScenarioGround ground;
  ground.drying_mm_per_h = 0.0;  // never dries
  physics::WetGround wet(ground);
  const Eigen::Vector2d centre(0.0, 20.0);
  // 3.14 L/min over pi m^2: 1 mm/min, for 3 s: 0.05 mm.
  for (int step = 1; step <= 150; ++step)
    wet.add(splash_at(centre, std::numbers::pi), 0.02 * step, 0.02);
  EXPECT_NEAR(wet.water_mm(centre, 3.0), 0.05, 1e-9);
  EXPECT_NEAR(wet.wetness(centre, 3.0), 0.5, 1e-6);
  EXPECT_NEAR(wet.water_mm(centre, 1e5), 0.05, 1e-9);
}

TEST(WetGround, TheMapForTheRendererHoldsTheWettedCellsWithADryBorder) {
  physics::WetGround wet(ScenarioGround{});
  EXPECT_TRUE(wet.rendered(0.0).wetness.empty());
  wet.add(splash_at({5.0, -5.0}), 0.02, 0.02);
  const RenderedWetGround map = wet.rendered(0.02);
  ASSERT_FALSE(map.wetness.empty());
  // The splash (2 m across) in 0.25 m cells, and one dry cell each side.
  EXPECT_EQ(map.wetness.cols, 9 + 2);
  EXPECT_EQ(map.wetness.rows, 9 + 2);
  EXPECT_FLOAT_EQ(map.wetness.at<float>(0, 0), 0.0F);
  const int centre_column = static_cast<int>(std::lround((5.0 - map.origin_m.x()) / map.cell_m));
  const int centre_row = static_cast<int>(std::lround((-5.0 - map.origin_m.y()) / map.cell_m));
  EXPECT_GT(map.wetness.at<float>(centre_row, centre_column), 0.0F);
  // Dry again: nothing to draw.
  EXPECT_TRUE(wet.rendered(1e6).wetness.empty());
}

FireTruth burning_fire(double water_lpm, double wetted_m2 = 0.2) {
  FireTruth fire;
  fire.burning = true;
  fire.intensity = 1.0;
  fire.water_on_flames_lpm = water_lpm;
  fire.wetted_burning_area_m2 = wetted_m2;
  fire.water_on_flames_m = {25.0, 25.0};
  return fire;
}

double fog_total(const std::vector<RenderedSteamPuff>& puffs) {
  double total = 0.0;
  for (const RenderedSteamPuff& puff : puffs) {
    total += puff.optical_depth * puff.radius_m * puff.radius_m;
  }
  return total;
}

double highest_m(const std::vector<RenderedSteamPuff>& puffs) {
  double top = 0.0;
  for (const RenderedSteamPuff& puff : puffs) top = std::max(top, puff.centre_m.z());
  return top;
}

TEST(SteamPlume, RisesAndDriftsDownwindOnlyWhileWaterFallsOnTheFlames) {
  physics::SteamPlume plume;
  const Eigen::Vector2d wind(3.0, -1.0);
  // A fire without water, and water on a fire that is out: no steam.
  FireTruth out = burning_fire(1850.0);
  out.burning = false;
  for (int step = 0; step < 100; ++step) plume.step(0.02, {burning_fire(0.0), out}, wind);
  EXPECT_TRUE(plume.puffs().empty());
  // A fire wetted over 1 m^2: in a 3 m/s wind a pan's plume would be
  // diluted within a metre.
  for (int step = 0; step < 250; ++step) plume.step(0.02, {burning_fire(1850.0, 1.0)}, wind);
  ASSERT_GT(plume.puffs().size(), 5u);
  for (const RenderedSteamPuff& puff : plume.puffs()) {
    const Eigen::Vector3d offset = puff.centre_m - Eigen::Vector3d(25.0, 25.0, 0.3);
    // Carried with the wind as it rises: the horizontal offset along it.
    if (offset.z() < 0.5) continue;
    EXPECT_GT(offset.head<2>().normalized().dot(wind.normalized()), 0.999);
    EXPECT_NEAR(offset.head<2>().norm() / offset.z(), wind.norm() / 1.5, 1e-6);
  }
  // The water stops: what is in the air blows away and fades.
  for (int step = 0; step < 1000; ++step) plume.step(0.02, {burning_fire(0.0)}, wind);
  EXPECT_TRUE(plume.puffs().empty());
}

TEST(SteamPlume, TheAmountFollowsTheWaterOnTheFlamesUpToWhatTheirHeatCanBoil) {
  // Little water: all of it boils; twice the water, twice the steam.
  const double little = physics::SteamPlume::steam_kg_per_s(burning_fire(0.3));
  EXPECT_NEAR(little, 0.3 * 0.998 / 60.0, 1e-9);
  EXPECT_NEAR(physics::SteamPlume::steam_kg_per_s(burning_fire(0.6)), 2.0 * little, 1e-9);
  // A jet's worth: the heat of the wetted burning area bounds it, and more
  // wetted area boils more.
  const double jet = physics::SteamPlume::steam_kg_per_s(burning_fire(1850.0));
  EXPECT_NEAR(jet, 250e3 * 0.2 / 2.64e6, 1e-9);
  EXPECT_NEAR(physics::SteamPlume::steam_kg_per_s(burning_fire(1850.0, 0.4)), 2.0 * jet, 1e-9);
  // Knocked down, it boils less.
  FireTruth knocked = burning_fire(1850.0);
  knocked.intensity = 0.5;
  EXPECT_NEAR(physics::SteamPlume::steam_kg_per_s(knocked), 0.5 * jet, 1e-9);

  physics::SteamPlume small;
  physics::SteamPlume large;
  for (int step = 0; step < 100; ++step) {
    small.step(0.02, {burning_fire(0.3)}, {0.0, 0.0});
    large.step(0.02, {burning_fire(0.6)}, {0.0, 0.0});
  }
  // Twice the steam fills twice the air before the air takes it all up:
  // more fog, shown higher up.
  EXPECT_GT(fog_total(large.puffs()), 2.0 * fog_total(small.puffs()));
  EXPECT_GT(highest_m(large.puffs()), highest_m(small.puffs()) + 0.3);
}

// The renderer's view of (25, 25) from the fixture robot.
struct View {
  cv::Size size{640, 360};
  geometry::GroundLocaliser truth = test::make_truth(size);
  TrueCamera camera = test::camera_of(truth);
  RenderedView view{&camera, test::look_at({25.0, 25.0})};
  RenderSettings settings() const {
    RenderSettings s;
    s.size = size;
    s.noise_sigma = 0.0;
    s.steam_plume = true;
    return s;
  }
};

double mean_grey(const cv::Mat& frame, const cv::Rect& roi) {
  cv::Mat grey;
  cv::cvtColor(frame(roi), grey, cv::COLOR_BGR2GRAY);
  return cv::mean(grey)[0];
}

cv::Rect around(const TrueCamera& camera, const geometry::JointAngles& joints,
                const Eigen::Vector3d& point_m, int half_px) {
  const auto pixel = camera.pixel_from_world(point_m, joints);
  EXPECT_TRUE(pixel);
  if (!pixel) return {};
  return {static_cast<int>(pixel->x()) - half_px, static_cast<int>(pixel->y()) - half_px,
          2 * half_px, 2 * half_px};
}

TEST(WaterMarksRendering, WetGroundIsDrawnDarkerByTheWetSurfacesShare) {
  View v;
  SceneRenderer renderer(v.settings(), {});
  cv::Mat dry;
  renderer.render_visible(v.view, {}, RenderedJet{}, 1, dry);
  physics::WetGround wet(ScenarioGround{});
  for (int step = 1; step <= 50; ++step) wet.add(splash_at({25.0, 25.0}), 0.02 * step, 0.02);
  RenderedJet jet;
  jet.wet_ground = wet.rendered(1.0);
  cv::Mat wetted;
  renderer.render_visible(v.view, {}, jet, 1, wetted);
  const cv::Rect centre = around(v.camera, v.view.joints, {25.0, 25.0, 0.0}, 3);
  EXPECT_NEAR(mean_grey(wetted, centre) / mean_grey(dry, centre), 0.65, 0.02);
  // Three metres off, beyond the splash, the ground is as it was.
  const cv::Rect beside = around(v.camera, v.view.joints, {28.0, 25.0, 0.0}, 6);
  EXPECT_NEAR(mean_grey(wetted, beside), mean_grey(dry, beside), 0.5);
  // Two hours on it has dried.
  jet.wet_ground = wet.rendered(1.0 + kTwoHoursS);
  cv::Mat dried;
  renderer.render_visible(v.view, {}, jet, 1, dried);
  EXPECT_NEAR(mean_grey(dried, centre), mean_grey(dry, centre), 0.5);
}

TEST(WaterMarksRendering, SteamShowsWhiteOverTheFire) {
  View v;
  SceneRenderer renderer(v.settings(), {});
  physics::SteamPlume plume;
  for (int step = 0; step < 100; ++step) plume.step(0.02, {burning_fire(1850.0)}, {0.0, 0.0});
  ASSERT_FALSE(plume.puffs().empty());
  RenderedJet jet;
  jet.steam = plume.puffs();
  cv::Mat clear;
  cv::Mat steamy;
  renderer.render_visible(v.view, {}, RenderedJet{}, 1, clear);
  renderer.render_visible(v.view, {}, jet, 1, steamy);
  // Over the source, a metre up: whiter than the ground (about 95 grey).
  const cv::Rect above = around(v.camera, v.view.joints, {25.0, 25.0, 1.0}, 3);
  EXPECT_GT(mean_grey(steamy, above), mean_grey(clear, above) + 40.0);
  const cv::Rect away = around(v.camera, v.view.joints, {35.0, 25.0, 0.0}, 6);
  EXPECT_NEAR(mean_grey(steamy, away), mean_grey(clear, away), 0.5);
}

// The world: water from its own jet, the controller's part played by hand.
geometry::RobotGeometry robot() { return sim_test::roof_robot(); }

Scenario calm(const Eigen::Vector2d& wind_mps = Eigen::Vector2d::Zero()) {
  Scenario scenario = sim_test::still_scenario(wind_mps);
  scenario.camera.noise_sigma = 0.0;
  return scenario;
}

constexpr geometry::JointAngles kAim{45.0, 60.0};

void aim(SimWorld& world) {
  world.devices().azimuth.enable();
  world.devices().elevation.enable();
  world.devices().azimuth.move_to(kAim.theta1_deg, 30.0);
  world.devices().elevation.move_to(kAim.theta2_deg, 30.0);
  world.advance_to(world.now_s() + 3.0);
}

void water(SimWorld& world, bool on) {
  world.devices().pump.write(on);
  world.devices().valve.write(on);
}

// Where the world's water lands at kAim, once it has settled.
Eigen::Vector2d landing_at_aim(const Scenario& scenario) {
  SimWorld world(scenario, robot(), SimWiring{});
  aim(world);
  water(world, true);
  world.advance_to(world.now_s() + 6.0);
  EXPECT_TRUE(world.water().landing);
  return world.water().landing_m;
}

TEST(WaterMarksWorld, TheWaterStaysOnTheGroundMinutesAfterTheJetHasGone) {
  const Scenario scenario = calm();
  const Eigen::Vector2d landing_m = landing_at_aim(scenario);
  SimWorld world(scenario, robot(), SimWiring{});
  aim(world);
  water(world, true);
  world.advance_to(world.now_s() + 8.0);
  water(world, false);
  // Five minutes on, the jet long gone: the ground where it fell is darker.
  world.advance_to(world.now_s() + 300.0);
  EXPECT_FALSE(world.water().landing);
  // Dried at 0.5 mm/h since the last water came down (a flight after the
  // valve shut).
  EXPECT_NEAR(world.ground_water_mm(landing_m), 1.0 - 0.5 * 300.0 / 3600.0, 0.001);
  // Four metres nearer the robot it stayed dry.
  const Eigen::Vector2d beside_m = landing_m * (1.0 - 4.0 / landing_m.norm());
  EXPECT_DOUBLE_EQ(world.ground_water_mm(beside_m), 0.0);
  // The simulator's frames draw it only with RenderSettings::wet_ground
  // (off by default); WaterMarksRendering above draws the map itself.
  EXPECT_FALSE(RenderSettings{}.wet_ground);
}

TEST(WaterMarksWorld, SteamRisesOnlyWhileTheWaterFallsOnABurningFireAndDriftsDownwind) {
  const Eigen::Vector2d wind(0.0, 2.0);
  Scenario scenario = calm(wind);
  const Eigen::Vector2d landing_m = landing_at_aim(scenario);
  ScenarioFire fire;
  fire.x_m = landing_m.x();
  fire.y_m = landing_m.y();
  fire.dose_l_per_m2 = 1e4;  // burns on under the water
  scenario.fires.push_back(fire);
  fire.x_m = landing_m.x() - 10.0;  // one the water never reaches
  scenario.fires.push_back(fire);
  SimWorld world(scenario, robot(), SimWiring{});
  aim(world);
  EXPECT_TRUE(world.steam().empty()) << "burning, with no water on it";
  water(world, true);
  world.advance_to(world.now_s() + 6.0);
  ASSERT_GT(world.fires()[0].water_on_flames_lpm, 0.0);
  EXPECT_DOUBLE_EQ(world.fires()[1].water_on_flames_lpm, 0.0);
  ASSERT_FALSE(world.steam().empty());
  for (const RenderedSteamPuff& puff : world.steam()) {
    // Over the fire under the water, downwind of it, never the other.
    const Eigen::Vector2d from_fire = puff.centre_m.head<2>() - landing_m;
    EXPECT_LT(from_fire.norm(), 30.0);
    if (puff.centre_m.z() > 1.0) {
      EXPECT_GT(from_fire.normalized().dot(wind.normalized()), 0.95);
    }
  }
  water(world, false);
  world.advance_to(world.now_s() + 25.0);
  EXPECT_TRUE(world.steam().empty()) << "the water stopped: the plume has blown away";
}

TEST(WaterMarksRendering, TheSimulatorsDefaultDrawsNoSteamYet) {
  View v;
  RenderSettings settings = v.settings();
  settings.steam_plume = RenderSettings{}.steam_plume;
  ASSERT_FALSE(settings.steam_plume);
  SceneRenderer renderer(settings, {});
  physics::SteamPlume plume;
  for (int step = 0; step < 100; ++step) plume.step(0.02, {burning_fire(1850.0)}, {0.0, 0.0});
  RenderedJet jet;
  jet.steam = plume.puffs();
  cv::Mat with;
  cv::Mat without;
  renderer.render_visible(v.view, {}, jet, 1, with);
  renderer.render_visible(v.view, {}, RenderedJet{}, 1, without);
  EXPECT_EQ(cv::norm(with, without, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace firetrack::sim
