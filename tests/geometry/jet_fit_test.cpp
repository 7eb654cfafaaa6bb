// The jet fit (drag and exit speed coefficient from observed landings) and
// the range table. The shots here are flown with JetBallistics itself, so
// that the fit's own arithmetic is checked against known answers; the hil
// tests (tests/hil/wrong_model_test.cpp) check it against the simulated
// world, which is not this model.

#include "firetrack/geometry/jet_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace firetrack::geometry {
namespace {

RobotKinematics kinematics(double joint2_offset_deg = 0.0) {
  RobotGeometry geometry;
  geometry.height_m = 25.0;
  geometry.link_m = 0.6;
  geometry.joint2_zero_offset_deg = joint2_offset_deg;
  return RobotKinematics(geometry);
}

JetParameters configured() {
  JetParameters jet;
  jet.pressure_mpa = 0.8;
  jet.nozzle_velocity_coefficient = 0.97;
  jet.drag_per_m = 0.012;
  return jet;
}

std::vector<JetShot> shots_of(const JetParameters& real, const std::vector<double>& theta2_deg,
                              double azimuth_deg = 30.0) {
  const JetBallistics jet(kinematics(), real);
  std::vector<JetShot> shots;
  for (const double theta2 : theta2_deg) {
    const JointAngles command{azimuth_deg, theta2};
    shots.push_back({command, jet.landing(command)->ground_m});
  }
  return shots;
}

TEST(JetFit, RecoversDragAndSpeedFromShotsAtSeveralElevations) {
  const JetParameters real = with_fit(configured(), 0.024, 0.9);
  const auto shots = shots_of(real, {50.0, 60.0, 70.0, 80.0, 90.0, 100.0});
  const auto fit = fit_jet(kinematics(), configured(), shots, {});
  ASSERT_TRUE(fit) << fit.error();
  EXPECT_NEAR(fit->drag_per_m, 0.024, 0.024 * 0.03);
  EXPECT_NEAR(fit->nozzle_velocity_coefficient, 0.9, 0.01);
  EXPECT_LT(fit->rms_residual_m, 0.05);
  ASSERT_EQ(fit->residuals_m.size(), shots.size());
  EXPECT_FALSE(fit->drag_at_bound);
  EXPECT_FALSE(fit->velocity_coefficient_at_bound);
}

TEST(JetFit, OneElevationIsMatchedAndTheRestIsTheConfigurationsPull) {
  const JetParameters real = with_fit(configured(), 0.024, 0.9);
  const auto shots = shots_of(real, {75.0});
  const auto fit = fit_jet(kinematics(), configured(), shots, {});
  ASSERT_TRUE(fit) << fit.error();
  // The one range is met (the pull is weak beside it) ...
  EXPECT_LT(std::abs(fit->residuals_m[0]), 0.1);
  // ... and nearby elevations are predicted far better than by the model.
  const JetBallistics fitted(
      kinematics(), with_fit(configured(), fit->drag_per_m, fit->nozzle_velocity_coefficient));
  const JetBallistics truth(kinematics(), real);
  const JetBallistics model(kinematics(), configured());
  for (const double theta2 : {70.0, 80.0}) {
    const double true_range = truth.landing({30.0, theta2})->range_m();
    EXPECT_LT(std::abs(fitted.landing({30.0, theta2})->range_m() - true_range),
              0.25 * std::abs(model.landing({30.0, theta2})->range_m() - true_range))
        << theta2;
  }
}

TEST(JetFit, StaysWithinItsBoundsAndSaysSo) {
  const JetParameters real = with_fit(configured(), 0.05, 0.9);
  const auto shots = shots_of(real, {50.0, 70.0, 90.0});
  JetFitBounds bounds;
  bounds.drag_max_per_m = 0.03;
  const auto fit = fit_jet(kinematics(), configured(), shots, bounds);
  ASSERT_TRUE(fit) << fit.error();
  EXPECT_LE(fit->drag_per_m, 0.03 + 1e-12);
  EXPECT_TRUE(fit->drag_at_bound);
  EXPECT_GT(fit->rms_residual_m, 0.1);  // the bounded jet cannot explain them
}

TEST(JetFit, AJointZeroOffsetIsTheKinematicsNotTheJet) {
  // The shots' commands are joint angles; the fit flies them through the
  // same kinematics, so an offset the kinematics know is not learned as drag.
  const JetParameters real = with_fit(configured(), 0.018, 0.95);
  const JetBallistics jet(kinematics(2.0), real);
  std::vector<JetShot> shots;
  for (const double theta2 : {55.0, 70.0, 85.0}) {
    shots.push_back({{0.0, theta2}, jet.landing({0.0, theta2})->ground_m});
  }
  const auto fit = fit_jet(kinematics(2.0), configured(), shots, {});
  ASSERT_TRUE(fit) << fit.error();
  EXPECT_NEAR(fit->drag_per_m, 0.018, 0.018 * 0.03);
  EXPECT_NEAR(fit->nozzle_velocity_coefficient, 0.95, 0.01);
}

TEST(JetFit, RefusesWhatItCannotFit) {
  EXPECT_FALSE(fit_jet(kinematics(), configured(), {}, {}));
  std::vector<JetShot> shots = shots_of(configured(), {60.0});
  shots[0].landing_m.x() = std::nan("");
  const auto not_finite = fit_jet(kinematics(), configured(), shots, {});
  ASSERT_FALSE(not_finite);
  EXPECT_NE(not_finite.error().find("shot 1"), std::string::npos) << not_finite.error();
  JetFitBounds backwards;
  backwards.drag_min_per_m = 0.05;
  backwards.drag_max_per_m = 0.01;
  EXPECT_FALSE(fit_jet(kinematics(), configured(), shots_of(configured(), {60.0}), backwards));
}

TEST(JetRangeTable, ItsReachIsTheFarthestLandingWithinJoint2sLimits) {
  const JetBallistics jet(kinematics(), configured());
  const JetRangeTable table(jet, 0.0, 120.0);
  double farthest_m = 0.0;
  for (double theta2 = 0.0; theta2 <= 120.0; theta2 += 0.1) {
    farthest_m = std::max(farthest_m, jet.landing({0.0, theta2})->range_m());
  }
  EXPECT_NEAR(table.reach_m(), farthest_m, 0.01);
  // Limits that stop joint 2 below the best elevation shorten the reach.
  const JetRangeTable limited(jet, 0.0, 80.0);
  EXPECT_NEAR(limited.reach_m(), jet.landing({0.0, 80.0})->range_m(), 1e-3);
  EXPECT_NEAR(limited.reach_theta2_deg(), 80.0, 1e-9);
}

TEST(JetRangeTable, TheElevationForARangeLandsThere) {
  const JetBallistics jet(kinematics(), configured());
  const JetRangeTable table(jet, 0.0, 120.0);
  for (const double range_m : {5.0, 20.0, 45.0, 70.0}) {
    const auto theta2 = table.theta2_for_range_deg(range_m);
    ASSERT_TRUE(theta2) << range_m;
    EXPECT_LT(*theta2, table.reach_theta2_deg());  // the rising side
    EXPECT_NEAR(jet.landing({12.0, *theta2})->range_m(), range_m, 0.01) << range_m;
    EXPECT_NEAR(*table.range_at_m(*theta2), range_m, 1e-6);
  }
  EXPECT_FALSE(table.theta2_for_range_deg(table.reach_m() + 0.5));
  EXPECT_FALSE(table.range_at_m(130.0));
}

}  // namespace
}  // namespace firetrack::geometry
