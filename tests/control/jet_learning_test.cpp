// What the controller learns of its jet (control::JetLearning) and how the
// aim map is re-based on it (AimMap::rebase). The pairs here are flown with
// JetBallistics at other parameters, so that the answers are known; the hil
// tests check the same against the simulated world.

#include "firetrack/control/jet_learning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firetrack/control/aim_map.hpp"

namespace firetrack::control {
namespace {

geometry::RobotKinematics kinematics() {
  geometry::RobotGeometry robot;
  robot.height_m = 25.0;
  robot.link_m = 0.6;
  return geometry::RobotKinematics(robot);
}

geometry::JetParameters configured() {
  geometry::JetParameters jet;
  jet.pressure_mpa = 0.8;
  jet.nozzle_velocity_coefficient = 0.97;
  jet.drag_per_m = 0.012;
  return jet;
}

geometry::AimLimits limits() {
  geometry::AimLimits aim;
  aim.monitoring_radius_m = 65.0;
  return aim;
}

class JetLearningTest : public ::testing::Test {
 protected:
  const geometry::JetBallistics model{kinematics(), configured()};
  const geometry::JetBallistics real{kinematics(), geometry::with_fit(configured(), 0.024, 0.9)};

  Eigen::Vector2d real_landing(const geometry::JointAngles& command) const {
    return real.landing(command)->ground_m;
  }
};

TEST_F(JetLearningTest, BeforeAnyPairTheConfiguredJetIsUsed) {
  const JetLearning learning({}, model, limits());
  EXPECT_FALSE(learning.fitted());
  EXPECT_EQ(&learning.jet(), &model);
  EXPECT_EQ(*learning.elevation_correction_deg(40.0), 0.0);
  EXPECT_NEAR(learning.reach_m(), geometry::JetRangeTable(model, 0.0, 120.0).reach_m(), 1e-9);
  EXPECT_FALSE(learning.elevation_correction_deg(learning.reach_m() + 1.0));
}

TEST_F(JetLearningTest, APairFitsTheJetAndTheElevationItNeeds) {
  JetLearning learning({}, model, limits());
  const std::uint64_t revision = learning.revision();
  const geometry::JointAngles command{45.0, 74.0};
  EXPECT_TRUE(learning.learn(command, real_landing(command)));
  EXPECT_NE(learning.revision(), revision);
  ASSERT_TRUE(learning.fitted());
  // At the elevation it was shown, the learned jet lands where the real one does.
  EXPECT_NEAR(learning.jet().landing(command)->range_m(), real_landing(command).norm(), 0.05);
  // For a nearby range it adds to joint 2 what the real jet needs over the
  // configured one, to a fraction of a degree (one elevation seen).
  const double range_m = 42.0;
  const geometry::JetRangeTable real_table(real, 0.0, 120.0);
  const geometry::JetRangeTable model_table(model, 0.0, 120.0);
  const double needed_deg =
      *real_table.theta2_for_range_deg(range_m) - *model_table.theta2_for_range_deg(range_m);
  ASSERT_TRUE(learning.elevation_correction_deg(range_m));
  EXPECT_GT(needed_deg, 5.0);
  EXPECT_NEAR(*learning.elevation_correction_deg(range_m), needed_deg, 0.5);
  // And its reach is the real jet's to a few metres, not the model's.
  EXPECT_NEAR(learning.reach_m(), real_table.reach_m(), 3.0);
  EXPECT_GT(model_table.reach_m() - learning.reach_m(), 15.0);
}

TEST_F(JetLearningTest, RefusesWaterNoJetWithinTheBoundsCouldHaveThrown) {
  JetLearning learning({}, model, limits());
  const geometry::JointAngles command{45.0, 74.0};
  // 150 m out at 74 degrees: beyond the strongest jet the bounds allow.
  EXPECT_FALSE(learning.learn(command, {106.0, 106.0}));
  // 5 m out: short of the weakest.
  EXPECT_FALSE(learning.learn(command, {3.5, 3.5}));
  EXPECT_FALSE(learning.learn(command, {std::nan(""), 1.0}));
  EXPECT_TRUE(learning.shots().empty());
  EXPECT_FALSE(learning.fitted());
}

TEST_F(JetLearningTest, WaitsForMinShotsKeepsMaxShotsAndCanBeDisabled) {
  JetLearningConfig config;
  config.min_shots = 2;
  config.max_shots = 3;
  JetLearning learning(config, model, limits());
  const std::vector<double> elevations{40.0, 60.0, 80.0, 100.0};
  EXPECT_FALSE(learning.learn({0.0, elevations[0]}, real_landing({0.0, elevations[0]})));
  EXPECT_FALSE(learning.fitted());
  EXPECT_TRUE(learning.learn({0.0, elevations[1]}, real_landing({0.0, elevations[1]})));
  EXPECT_TRUE(learning.fitted());
  for (std::size_t i = 2; i < elevations.size(); ++i) {
    learning.learn({0.0, elevations[i]}, real_landing({0.0, elevations[i]}));
  }
  ASSERT_EQ(learning.shots().size(), 3u);
  EXPECT_EQ(learning.shots().front().command.theta2_deg, 60.0);  // the oldest went
  // From several elevations both parameters come out.
  EXPECT_NEAR(learning.fit()->drag_per_m, 0.024, 0.024 * 0.05);
  EXPECT_NEAR(learning.fit()->nozzle_velocity_coefficient, 0.9, 0.01);

  config.enabled = false;
  JetLearning off(config, model, limits());
  EXPECT_FALSE(off.learn({0.0, 74.0}, real_landing({0.0, 74.0})));
  EXPECT_TRUE(off.shots().empty());
}

TEST_F(JetLearningTest, RestoreFitsTheStoredPairsAndResetForgetsThem) {
  JetLearning first({}, model, limits());
  for (const double theta2 : {60.0, 75.0, 90.0}) {
    first.learn({10.0, theta2}, real_landing({10.0, theta2}));
  }
  JetLearning second({}, model, limits());
  second.restore(first.shots());
  ASSERT_TRUE(second.fitted());
  // The same minimum, whether reached pair by pair (each fit starting from
  // the last) or at once.
  EXPECT_NEAR(second.fit()->drag_per_m, first.fit()->drag_per_m, 1e-4 * first.fit()->drag_per_m);
  EXPECT_NEAR(second.fit()->nozzle_velocity_coefficient, first.fit()->nozzle_velocity_coefficient,
              1e-4);
  const std::uint64_t revision = second.revision();
  second.reset();
  EXPECT_FALSE(second.fitted());
  EXPECT_TRUE(second.shots().empty());
  EXPECT_NE(second.revision(), revision);
  EXPECT_EQ(&second.jet(), &model);
}

TEST_F(JetLearningTest, ACopyIsIndependentOfItsOriginal) {
  JetLearning original({}, model, limits());
  original.learn({0.0, 74.0}, real_landing({0.0, 74.0}));
  const JetLearning copy = original;
  original.reset();
  ASSERT_TRUE(copy.fitted());
  EXPECT_NE(&copy.jet(), &model);
  EXPECT_GT(copy.jet().parameters().drag_per_m, 0.015);
}

TEST(AimMapRebase, EachBinLosesTheShiftAtItsCentreAndBinsWithNoneAreDropped) {
  AimMap map;
  const auto polar = [](double azimuth_deg, double range_m) {
    const double radians = azimuth_deg * M_PI / 180.0;
    return Eigen::Vector2d(range_m * std::cos(radians), range_m * std::sin(radians));
  };
  map.learn(polar(45.0, 22.5), {0.2, 3.0});
  map.learn(polar(45.0, 57.5), {0.1, 4.0});
  const std::uint64_t revision = map.revision();
  map.rebase([](const Eigen::Vector2d& centre_m) -> std::optional<geometry::JointAngles> {
    if (centre_m.norm() > 50.0) return std::nullopt;  // the new jet does not reach it
    return geometry::JointAngles{0.0, 0.1 * centre_m.norm()};
  });
  EXPECT_NE(map.revision(), revision);
  ASSERT_EQ(map.bins().size(), 1u);
  // The bin's centre is 22.5 m out: 2.25 degrees of its 3 are now the jet's.
  EXPECT_NEAR(map.centre_m(map.bins()[0]).norm(), 22.5, 1e-9);
  EXPECT_NEAR(map.bins()[0].delta_theta2_deg, 0.75, 1e-9);
  EXPECT_NEAR(map.bins()[0].delta_theta1_deg, 0.2, 1e-12);
  EXPECT_EQ(map.bins()[0].samples, 1);
}

}  // namespace
}  // namespace firetrack::control
