// fit_shots recovers a known compensation from the shots it produces, reports
// residuals when the landings are noisy, and refuses shots that cannot
// determine the fit, naming the shot or the segment.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "firetrack/geometry/jet_fit.hpp"
#include "shots_fixture.hpp"

namespace firetrack::app::calibration {
namespace {

using ::testing::HasSubstr;
using namespace firetrack::app::calibration::shots_testing;

class ShotsFit : public ::testing::Test {
 protected:
  FiretrackConfig config = load_config(kSimConfig);
  KnownCompensation truth;
};

TEST_F(ShotsFit, RecoversTheKnownSlopesExactly) {
  const auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_TRUE(fit.has_value()) << fit.error();
  ASSERT_EQ(fit->slopes.size(), truth.slopes.size());
  for (std::size_t i = 0; i < truth.slopes.size(); ++i) {
    EXPECT_NEAR(fit->slopes[i], truth.slopes[i], 1e-9) << "k" << (i + 1);
  }
  EXPECT_LT(fit->rms_residual_deg, 1e-9);
  EXPECT_LT(fit->max_abs_residual_m, 1e-6);
  ASSERT_EQ(fit->shots.size(), shots.size());
  EXPECT_EQ(fit->shots[3].line, shots[3].line);
}

TEST_F(ShotsFit, AppliesTheJointZeroOffsets) {
  config.robot.joint1_zero_offset_deg = 7.0;
  config.robot.joint2_zero_offset_deg = -1.5;
  const auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_TRUE(fit.has_value()) << fit.error();
  for (std::size_t i = 0; i < truth.slopes.size(); ++i) {
    EXPECT_NEAR(fit->slopes[i], truth.slopes[i], 1e-9) << "k" << (i + 1);
  }
}

TEST_F(ShotsFit, UsesTheConfigsBreakpointsUnlessGiven) {
  config.compensation_breakpoints_deg = truth.breakpoints_deg;
  const auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  const auto fit = fit_shots(shots, config);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  EXPECT_EQ(fit->breakpoints_deg, truth.breakpoints_deg);
  // One segment over the same shots: a worse fit, but a fit.
  const auto line_fit = fit_shots(shots, config, {{0.0, 90.0}});
  ASSERT_TRUE(line_fit.has_value()) << line_fit.error();
  EXPECT_EQ(line_fit->slopes.size(), 1u);
  EXPECT_GT(line_fit->rms_residual_deg, 0.5);
}

TEST_F(ShotsFit, NoisyLandingsGiveResidualsInDegreesAndMetres) {
  const double noise_m = 0.3;
  const auto shots = simulated_shots(config, truth, 5.0, 70.0, 0.5, noise_m);
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_TRUE(fit.has_value()) << fit.error();
  for (std::size_t i = 0; i < truth.slopes.size(); ++i) {
    EXPECT_NEAR(fit->slopes[i], truth.slopes[i], 0.08) << "k" << (i + 1);
  }
  EXPECT_GT(fit->rms_residual_deg, 0.0);
  // Residuals in metres at the ground come out near the noise put in
  // (a little under: the fit absorbs some of it).
  EXPECT_GT(fit->rms_residual_m, 0.5 * noise_m);
  EXPECT_LT(fit->rms_residual_m, 1.5 * noise_m);
  double sum_squares = 0.0;
  for (const ShotResidual& shot : fit->shots) {
    sum_squares += shot.residual_deg * shot.residual_deg;
    EXPECT_NEAR(shot.residual_deg, shot.fitted_compensation_deg - shot.observed_compensation_deg,
                1e-9);
  }
  EXPECT_NEAR(std::sqrt(sum_squares / static_cast<double>(fit->shots.size())),
              fit->rms_residual_deg, 1e-12);
}

TEST_F(ShotsFit, ResidualInMetresIsWhereTheFittedAimWouldLand) {
  // One shot landed 1 m long; the fit over the others is exact, so this
  // shot's residual says by how much the fitted aim misses its landing point.
  auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  const std::size_t bad = 40;  // line of sight 45 deg
  const double sight_deg =
      std::atan(shots[bad].range_m / config.robot.height_m) * 180.0 / std::numbers::pi;
  ASSERT_NEAR(sight_deg, 45.0, 1e-9);
  shots[bad].range_m += 1.0;
  shots[bad].landing_m = shots[bad].landing_m->normalized() * shots[bad].range_m;
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_TRUE(fit.has_value()) << fit.error();
  // This shot's water flew 1 m farther than the fitted curve says it
  // should: the fitted aim, with water like this shot's, lands about 1 m
  // beyond its landing point (less the share of it the fit absorbed).
  EXPECT_GT(fit->shots[bad].residual_m, 0.8);
  EXPECT_LT(fit->shots[bad].residual_m, 1.05);
}

TEST_F(ShotsFit, BallisticShotsGiveTheGeometryFitAndTrueResidualsInMetres) {
  // Shots of the config's own jet model (gravity and drag), as on site.
  const GeometryModel model(config);
  std::vector<TestShot> shots;
  for (double theta2_deg = 5.0; theta2_deg <= 95.0; theta2_deg += 1.0) {
    const auto landing = model.jet.landing({45.0, theta2_deg});
    ASSERT_TRUE(landing.has_value()) << theta2_deg;
    shots.push_back({static_cast<int>(shots.size()) + 1, 45.0, theta2_deg, landing->ground_m,
                     landing->range_m()});
  }
  const auto fit = fit_shots(shots, config);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  // The same least-squares fit as the geometry library's, not a second one.
  std::vector<geometry::CompensationShot> samples;
  for (const TestShot& shot : shots) samples.push_back({shot.theta2_deg, shot.range_m});
  const auto direct = geometry::fit_compensation_slopes(samples, config.robot.height_m,
                                                        config.compensation_breakpoints_deg);
  ASSERT_TRUE(direct.has_value()) << geometry::name(direct.error().kind);
  ASSERT_EQ(fit->slopes.size(), direct->slopes.size());
  for (std::size_t i = 0; i < direct->slopes.size(); ++i) {
    EXPECT_NEAR(fit->slopes[i], direct->slopes[i], 1e-12);
  }
  EXPECT_GT(fit->rms_residual_deg, 0.0);
  // residual_m is where the fitted aim at each landing point actually puts
  // the water, to first order: fly it and compare. Within the monitoring
  // radius only: near the jet's greatest range, the range hardly grows with
  // the elevation and the first-order figure overstates the miss.
  int compared = 0;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (shots[i].range_m > config.limits.monitoring_radius_m) continue;
    ++compared;
    const ShotResidual& residual = fit->shots[i];
    const auto aimed =
        model.jet.landing({45.0, residual.line_of_sight_deg + residual.fitted_compensation_deg});
    ASSERT_TRUE(aimed.has_value());
    const double miss_m = aimed->range_m() - shots[i].range_m;
    EXPECT_NEAR(residual.residual_m, miss_m, 0.05 + 0.3 * std::abs(miss_m)) << "shot " << i + 1;
  }
  EXPECT_GT(compared, 60);
}

// The jet fitted beside the slopes: shots of a jet with other drag and exit
// speed than configured give that jet back, its reach and a [jet] fragment
// the configuration reads.
TEST_F(ShotsFit, FitsTheRealJetToTheSameShotsWithItsReachAndFragment) {
  const GeometryModel model(config);
  const geometry::JetBallistics real(model.kinematics, geometry::with_fit(config.jet, 0.02, 0.93));
  std::vector<TestShot> shots;
  for (double theta2_deg = 5.0; theta2_deg <= 95.0; theta2_deg += 5.0) {
    const auto landing = real.landing({45.0, theta2_deg});
    ASSERT_TRUE(landing.has_value()) << theta2_deg;
    shots.push_back({static_cast<int>(shots.size()) + 1, 45.0, theta2_deg, landing->ground_m,
                     landing->range_m()});
  }
  const auto fit = fit_shots(shots, config);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  ASSERT_TRUE(fit->jet) << fit->jet_refusal;
  EXPECT_NEAR(fit->jet->drag_per_m, 0.02, 0.02 * 0.03);
  EXPECT_NEAR(fit->jet->nozzle_velocity_coefficient, 0.93, 0.01);
  EXPECT_LT(fit->jet->rms_residual_m, 0.05);
  ASSERT_EQ(fit->jet->residuals_m.size(), shots.size());
  const geometry::JetRangeTable table(real, config.limits.joint2_min_deg,
                                      config.limits.joint2_max_deg);
  EXPECT_NEAR(fit->jet->reach_m, table.reach_m(), 0.5);

  // sim.toml with its [jet] section replaced by the fragment.
  std::ifstream file(kSimConfig);
  std::stringstream text;
  text << file.rdbuf();
  std::string toml = text.str();
  const std::size_t start = toml.find("\n[jet]\n") + 1;
  const std::size_t end = toml.find("\n[", start + 1);
  ASSERT_NE(start, 0u);
  toml.replace(start, end + 1 - start, fit->jet->config_fragment + "\n");
  const FiretrackConfig read_back = parse_config(toml, "jet-fragment.toml");
  EXPECT_NEAR(read_back.jet.drag_per_m, fit->jet->drag_per_m, 1e-6);
  EXPECT_NEAR(read_back.jet.nozzle_velocity_coefficient, fit->jet->nozzle_velocity_coefficient,
              1e-6);
  EXPECT_EQ(read_back.jet.pressure_mpa, config.jet.pressure_mpa);
}

TEST(JetFragment, AnExitSpeedAboveBernoullisRaisesThePressureInstead) {
  geometry::JetParameters configured;
  configured.pressure_mpa = 0.8;
  const std::string fragment = jet_fragment(configured, 0.006, 1.1);
  EXPECT_THAT(fragment, HasSubstr("nozzle_velocity_coefficient = 1.0\n"));
  // The same exit speed: 1.1 sqrt(0.8) = 1.0 sqrt(0.968).
  EXPECT_THAT(fragment, HasSubstr("pressure_mpa = 0.968\n"));
  EXPECT_THAT(fragment, HasSubstr("drag_per_m = 0.006\n"));
}

TEST_F(ShotsFit, RefusesASegmentWithoutShotsNamingIt) {
  // Lines of sight 5 to 48 deg: segments from 50 deg on are empty.
  const auto shots = simulated_shots(config, truth, 5.0, 48.0, 1.0);
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(),
              HasSubstr("segment 3 (slope k3, line of sight 50 to 55 deg) has no shot"));
}

TEST_F(ShotsFit, RefusesAllShotsInOneSegment) {
  const auto shots = simulated_shots(config, truth, 36.0, 49.0, 0.5);
  const auto fit = fit_shots(shots, config, {{0.0, 35.0, 50.0}});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(), HasSubstr("segment 1 (slope k1, line of sight 0 to 35 deg)"));
}

TEST_F(ShotsFit, RefusesAnEmptyGapBetweenShots) {
  // Shots on both sides of 55 to 60 deg but none inside it.
  auto low = simulated_shots(config, truth, 5.0, 54.0, 1.0);
  const auto high = simulated_shots(config, truth, 61.0, 70.0, 1.0);
  low.insert(low.end(), high.begin(), high.end());
  const auto fit = fit_shots(low, config, {truth.breakpoints_deg});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(), HasSubstr("segment 4 (slope k4, line of sight 55 to 60 deg)"));
}

TEST_F(ShotsFit, RefusesFewerShotsThanSlopes) {
  const auto shots = simulated_shots(config, truth, 20.0, 60.0, 20.0);
  ASSERT_EQ(shots.size(), 3u);
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(), HasSubstr("fewer shots (3) than slopes to fit (5)"));
}

TEST_F(ShotsFit, RefusesALandingBehindTheNozzle) {
  auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  shots[7].line = 42;
  shots[7].landing_m = -*shots[7].landing_m;
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(), HasSubstr("shot 8 (line 42)"));
  EXPECT_THAT(fit.error(), HasSubstr("not in front of the nozzle"));
}

TEST_F(ShotsFit, RefusesACommandBeyondJoint2sLimits) {
  auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  shots[2].theta2_deg = config.limits.joint2_max_deg + 1.0;
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(), HasSubstr("shot 3"));
  EXPECT_THAT(fit.error(), HasSubstr("outside joint 2's limits"));
}

TEST_F(ShotsFit, RefusesNonFiniteValues) {
  auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  shots[4].range_m = std::numeric_limits<double>::quiet_NaN();
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(), HasSubstr("shot 5"));
  EXPECT_THAT(fit.error(), HasSubstr("not finite"));
}

TEST_F(ShotsFit, RefusesBadBreakpoints) {
  const auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  const auto fit = fit_shots(shots, config, {{0.0, 50.0, 40.0}});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(), HasSubstr("breakpoint 3"));
}

}  // namespace
}  // namespace firetrack::app::calibration
