// The simulated jet as water in flight, through the world: the water lands
// where the world's own jet physics puts it, one time of flight after it
// left; an aim change reaches the ground a time of flight later; water in
// the air still lands after the valve closes; a valve that strokes lets
// the water build up; the same seed gives the same water.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "physics/nozzle_pose.hpp"
#include "physics/water_physics.hpp"
#include "sim_test_world.hpp"

namespace firetrack::sim {
namespace {

geometry::RobotGeometry robot() { return sim_test::roof_robot(); }

Scenario still_water() { return sim_test::still_scenario(); }

struct Jet {
  Eigen::Vector2d landing_m;
  double flight_s;
};

// The world's own jet at `joints` at the rated pressure in calm air, flown
// directly.
Jet expected(const Scenario& scenario, const geometry::JointAngles& joints) {
  const physics::NozzlePose pose = physics::nozzle_pose(robot(), joints);
  const physics::NozzleMount mount = physics::nozzle_mount(scenario.water, robot());
  physics::JetLaunch launch;
  launch.outlet_m = pose.outlet_m;
  launch.direction =
      physics::jet_direction(pose, mount.misalignment_right_rad, mount.misalignment_up_rad);
  launch.pressure_mpa = scenario.water.pressure_mpa;
  const physics::JetFlight flight =
      physics::fly_jet(physics::jet_setup(scenario.water), launch, 0.0);
  EXPECT_TRUE(flight.landed);
  return {flight.centroid_m, flight.flight_time_s};
}

class SimWater : public ::testing::Test {
 protected:
  explicit SimWater(const Scenario& scenario = still_water())
      : scenario_(scenario), world_(scenario, robot(), SimWiring{}) {
    world_.devices().azimuth.enable();
    world_.devices().elevation.enable();
  }

  void aim(double theta2_deg) {
    world_.devices().azimuth.move_to(45.0, 30.0);
    world_.devices().elevation.move_to(theta2_deg, 30.0);
    world_.advance_to(world_.now_s() + 3.0);  // well past the move
  }

  void open() {
    world_.devices().pump.write(true);
    world_.devices().valve.write(true);
  }

  Scenario scenario_;
  SimWorld world_;
};

TEST_F(SimWater, TheFirstWaterLandsOneTimeOfFlightAfterTheValveOpens) {
  aim(60.0);
  const Jet jet = expected(scenario_, {45.0, 60.0});
  ASSERT_GT(jet.flight_s, 0.5);
  const double opened_s = world_.now_s();
  open();
  world_.advance_to(opened_s + jet.flight_s - 0.1);
  EXPECT_FALSE(world_.water().landing);
  world_.advance_to(opened_s + jet.flight_s + 0.1);
  ASSERT_TRUE(world_.water().landing);
  EXPECT_LT((world_.water().landing_m - jet.landing_m).norm(), 0.05);
  EXPECT_NEAR(world_.water().flight_time_s, jet.flight_s, 0.01);
}

TEST_F(SimWater, AnAimChangeReachesTheGroundATimeOfFlightLater) {
  aim(60.0);
  const Jet before = expected(scenario_, {45.0, 60.0});
  const Jet after = expected(scenario_, {45.0, 50.0});
  open();
  world_.advance_to(world_.now_s() + before.flight_s + 1.0);
  ASSERT_TRUE(world_.water().landing);
  // A fast step down: the nozzle is there within a few tenths of a second.
  world_.devices().elevation.move_to(50.0, 30.0);
  const double moved_s = world_.now_s();
  world_.advance_to(moved_s + 0.3);
  // Water that left before the move is still what lands.
  EXPECT_LT((world_.water().landing_m - before.landing_m).norm(), 0.3);
  world_.advance_to(moved_s + 1.0 + after.flight_s);
  ASSERT_TRUE(world_.water().landing);
  EXPECT_LT((world_.water().landing_m - after.landing_m).norm(), 0.05);
}

TEST_F(SimWater, WaterInTheAirStillLandsAfterTheValveCloses) {
  aim(60.0);
  const Jet jet = expected(scenario_, {45.0, 60.0});
  open();
  world_.advance_to(world_.now_s() + jet.flight_s + 1.0);
  ASSERT_TRUE(world_.water().landing);
  const double closed_s = world_.now_s();
  world_.devices().valve.write(false);
  world_.advance_to(closed_s + jet.flight_s - 0.2);
  EXPECT_TRUE(world_.water().landing);
  EXPECT_FALSE(world_.water().flowing);
  world_.advance_to(closed_s + jet.flight_s + 0.3);
  EXPECT_FALSE(world_.water().landing);
}

TEST_F(SimWater, TheFootprintIsLongerAlongTheRangeThanAcross) {
  aim(75.0);
  open();
  world_.advance_to(world_.now_s() + 5.0);
  const WaterTruth& water = world_.water();
  ASSERT_TRUE(water.landing);
  EXPECT_GT(water.footprint_along_m, 1.2 * water.footprint_across_m);
  EXPECT_GT(water.footprint_across_m, 0.0);
  // Along the range: from below the robot toward the landing.
  EXPECT_NEAR(water.footprint_along_unit.dot(water.landing_m.normalized()), 1.0, 1e-6);
}

class SimWaterSupply : public SimWater {
 protected:
  static Scenario stroking_valve() {
    Scenario scenario = still_water();
    scenario.supply.valve_stroke_s = 2.0;
    scenario.supply.flow_switch_delay_s = 0.5;
    return scenario;
  }
  SimWaterSupply() : SimWater(stroking_valve()) {}
};

TEST_F(SimWaterSupply, TheFlowBuildsOverTheValveStrokeAndTheSwitchFollowsLate) {
  aim(60.0);
  const double opened_s = world_.now_s();
  open();
  std::vector<double> flows;
  std::optional<double> switch_closed_s;
  while (world_.now_s() < opened_s + 3.0) {
    world_.advance_to(world_.now_s() + 0.1);
    flows.push_back(world_.water().flow_fraction);
    if (!switch_closed_s && world_.water().flow_switch) switch_closed_s = world_.now_s();
  }
  // Rising all through the stroke, full only at its end.
  for (std::size_t k = 1; k < 20; ++k) EXPECT_GT(flows[k], flows[k - 1]) << k;
  EXPECT_LT(flows[9], 0.7);    // half way through the stroke, 1 s
  EXPECT_GT(flows[19], 0.99);  // 2 s: fully open
  // The switch: threshold crossed, then its delay.
  ASSERT_TRUE(switch_closed_s.has_value());
  std::size_t crossed = 0;
  while (flows[crossed] < scenario_.supply.flow_switch_threshold) ++crossed;
  EXPECT_GE(*switch_closed_s - opened_s, 0.1 * static_cast<double>(crossed) + 0.5 - 0.1);
  EXPECT_LE(*switch_closed_s - opened_s, 0.1 * static_cast<double>(crossed + 1) + 0.5 + 0.01);
}

// The same seed blows the same wind and wanders the same way; another seed
// does not.
TEST(SimWaterSeed, TheSameSeedGivesTheSameWater) {
  const auto landings = [](std::uint64_t seed) {
    Scenario scenario;
    scenario.seed = seed;
    scenario.wind.mean_mps = {2.0, 1.0};
    scenario.wind.gust_mps = 1.0;
    SimWorld world(scenario, robot(), SimWiring{});
    world.devices().azimuth.enable();
    world.devices().elevation.enable();
    world.devices().elevation.move_to(70.0, 30.0);
    world.devices().pump.write(true);
    world.devices().valve.write(true);
    std::vector<Eigen::Vector2d> points;
    for (int k = 0; k < 40; ++k) {
      world.advance_to(4.0 + 0.25 * k);
      points.push_back(world.water().landing_m);
    }
    return points;
  };
  const auto first = landings(7);
  const auto again = landings(7);
  const auto other = landings(8);
  double differs_m = 0.0;
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k], again[k]) << k;
    differs_m = std::max(differs_m, (first[k] - other[k]).norm());
  }
  EXPECT_GT(differs_m, 0.1);
}

}  // namespace
}  // namespace firetrack::sim
