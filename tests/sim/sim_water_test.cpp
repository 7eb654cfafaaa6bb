// The simulated jet as water in flight: the first water lands one time of
// flight after the valve opens, an aim change reaches the ground a time of
// flight later, and water in the air still lands after the valve closes.

#include <gtest/gtest.h>

#include <vector>

#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::sim {
namespace {

struct Jet {
  Eigen::Vector2d landing_m;
  double flight_s;
};

class SimWater : public ::testing::Test {
 protected:
  SimWater() : world_(Scenario{}, robot(), SimWiring{}) {
    world_.devices().azimuth.enable();
    world_.devices().elevation.enable();
  }

  static geometry::RobotGeometry robot() {
    geometry::RobotGeometry geometry;
    geometry.height_m = 25.0;
    geometry.link_m = 0.6;
    return geometry;
  }

  // The jet model's landing for the default scenario's water at `joints`.
  static Jet expected(const geometry::JointAngles& joints) {
    geometry::JetParameters parameters;
    parameters.pressure_mpa = ScenarioWater{}.pressure_mpa;
    parameters.drag_per_m = ScenarioWater{}.drag_per_m;
    parameters.nozzle_velocity_coefficient = ScenarioWater{}.nozzle_velocity_coefficient;
    const geometry::JetBallistics jet(geometry::RobotKinematics(robot()), parameters);
    std::vector<Eigen::Vector3d> points;
    const auto landing = jet.trajectory(joints, 0.01, points);
    EXPECT_TRUE(landing.has_value());
    return {landing->ground_m, landing->flight_time_s};
  }

  void aim(double theta2_deg) {
    world_.devices().azimuth.move_to(45.0, 30.0);
    world_.devices().elevation.move_to(theta2_deg, 30.0);
    world_.advance_to(world_.now_s() + 3.0);  // well past the move
  }

  SimWorld world_;
};

TEST_F(SimWater, TheFirstWaterLandsOneTimeOfFlightAfterTheValveOpens) {
  aim(60.0);
  const Jet jet = expected({45.0, 60.0});
  ASSERT_GT(jet.flight_s, 0.5);
  const double opened_s = world_.now_s();
  world_.devices().valve.write(true);
  world_.advance_to(opened_s + jet.flight_s - 0.1);
  EXPECT_FALSE(world_.water().landing);
  world_.advance_to(opened_s + jet.flight_s + 0.1);
  ASSERT_TRUE(world_.water().landing);
  EXPECT_LT((world_.water().landing_m - jet.landing_m).norm(), 0.05);
}

TEST_F(SimWater, AnAimChangeReachesTheGroundATimeOfFlightLater) {
  aim(60.0);
  const Jet before = expected({45.0, 60.0});
  const Jet after = expected({45.0, 50.0});
  world_.devices().valve.write(true);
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
  const Jet jet = expected({45.0, 60.0});
  world_.devices().valve.write(true);
  world_.advance_to(world_.now_s() + jet.flight_s + 1.0);
  ASSERT_TRUE(world_.water().landing);
  const double closed_s = world_.now_s();
  world_.devices().valve.write(false);
  world_.advance_to(closed_s + jet.flight_s - 0.2);
  EXPECT_TRUE(world_.water().landing);
  world_.advance_to(closed_s + jet.flight_s + 0.3);
  EXPECT_FALSE(world_.water().landing);
}

}  // namespace
}  // namespace firetrack::sim
