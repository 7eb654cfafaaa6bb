// fit_shots recovers a known compensation from the shots it produces, reports
// residuals when the landings are noisy, and refuses shots that cannot
// determine the fit, naming the shot or the segment.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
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
  // This jet's reach (about 57 m) falls short of the 65 m radius: refused as
  // extrapolated unless let through, which this test is not about.
  ShotsFitOptions options;
  options.allow_extrapolation = true;
  const auto fit = fit_shots(shots, config, options);
  ASSERT_TRUE(fit.has_value()) << fit.error();
  EXPECT_EQ(fit->warnings.size(), 1u);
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

// The coverage report: per segment the shots whose line of sight falls in
// it, their spread and their residuals; the highest line of sight against
// the monitoring radius's.
TEST_F(ShotsFit, ReportsTheCoveragePerSegmentAndAgainstTheRadius) {
  const auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0, 0.3);
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_TRUE(fit.has_value()) << fit.error();
  const ShotsCoverage& coverage = fit->coverage;
  ASSERT_EQ(coverage.segments.size(), 5u);
  // Lines of sight 5..34, 35..49, 50..54, 55..59, 60..70 before the noise,
  // which moves a shot near a breakpoint across it; so from the fit's own.
  const std::vector<std::size_t> expected_counts{30, 15, 5, 5, 11};
  std::size_t counted = 0;
  double sum_squares_m = 0.0;
  for (std::size_t i = 0; i < coverage.segments.size(); ++i) {
    const SegmentCoverage& segment = coverage.segments[i];
    EXPECT_EQ(segment.from_deg, truth.breakpoints_deg[i]);
    EXPECT_EQ(segment.to_deg.has_value(), i + 1 < coverage.segments.size());
    EXPECT_NEAR(static_cast<double>(segment.shots.size()), static_cast<double>(expected_counts[i]),
                1.0)
        << "segment " << i + 1;
    double lowest = 90.0;
    double highest = 0.0;
    double segment_squares_m = 0.0;
    for (const std::size_t shot : segment.shots) {
      const double sight_deg = fit->shots[shot].line_of_sight_deg;
      EXPECT_GE(sight_deg, segment.from_deg);
      if (segment.to_deg) {
        EXPECT_LT(sight_deg, *segment.to_deg);
      }
      lowest = std::min(lowest, sight_deg);
      highest = std::max(highest, sight_deg);
      segment_squares_m += fit->shots[shot].residual_m * fit->shots[shot].residual_m;
    }
    EXPECT_DOUBLE_EQ(segment.spread_deg, highest - lowest);
    EXPECT_NEAR(segment.rms_residual_m,
                std::sqrt(segment_squares_m / static_cast<double>(segment.shots.size())), 1e-12);
    EXPECT_GT(segment.rms_residual_deg, 0.0);
    counted += segment.shots.size();
    sum_squares_m += segment_squares_m;
  }
  EXPECT_EQ(counted, shots.size());
  EXPECT_NEAR(std::sqrt(sum_squares_m / static_cast<double>(shots.size())), fit->rms_residual_m,
              1e-12);
  EXPECT_NEAR(coverage.segments[0].spread_deg, 29.0, 1.5);
  EXPECT_NEAR(coverage.radius_line_of_sight_deg, std::atan(65.0 / 25.0) * 180.0 / std::numbers::pi,
              1e-9);
  EXPECT_NEAR(coverage.highest_line_of_sight_deg, 70.0, 0.2);
  EXPECT_EQ(coverage.extrapolation_deg, 0.0);
  EXPECT_TRUE(fit->warnings.empty());
}

TEST_F(ShotsFit, RefusesASegmentWithASingleShotNumberingItFromOne) {
  // Lines of sight 5..54, one at 57, then 61..70: segment 4 rests on one shot.
  auto shots = simulated_shots(config, truth, 5.0, 54.0, 1.0);
  const auto single = simulated_shots(config, truth, 57.0, 57.0, 1.0);
  const auto high = simulated_shots(config, truth, 61.0, 70.0, 1.0);
  shots.insert(shots.end(), single.begin(), single.end());
  shots.insert(shots.end(), high.begin(), high.end());
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_FALSE(fit.has_value()) << fit->coverage.segments[3].shots.size();
  // The 51st shot, as the file counts them (from 1).
  EXPECT_THAT(fit.error(), HasSubstr("segment 4 (slope k4, line of sight 55 to 60 deg) has only 1 "
                                     "shot (shot 51, line of sight 57 deg)"));
  EXPECT_THAT(fit.error(), HasSubstr("at least 2 shots"));
}

TEST_F(ShotsFit, RefusesAFitExtrapolatedPastTheMarginUnlessAllowed) {
  // The radius's line of sight is 68.96 deg; the margin 2 deg by default.
  const auto short_shots = simulated_shots(config, truth, 5.0, 66.0, 1.0);
  const auto refused = fit_shots(short_shots, config, {truth.breakpoints_deg});
  ASSERT_FALSE(refused.has_value());
  EXPECT_THAT(refused.error(),
              HasSubstr("the highest shot (shot 62) has a line of sight of 66 deg"));
  EXPECT_THAT(refused.error(), HasSubstr("control.test_shots.max_extrapolation_deg = 2 deg"));
  EXPECT_THAT(refused.error(), HasSubstr("--allow-extrapolation"));

  ShotsFitOptions allowed{truth.breakpoints_deg};
  allowed.allow_extrapolation = true;
  const auto let_through = fit_shots(short_shots, config, allowed);
  ASSERT_TRUE(let_through.has_value()) << let_through.error();
  ASSERT_EQ(let_through->warnings.size(), 1u);
  EXPECT_THAT(let_through->warnings[0], HasSubstr("let through by --allow-extrapolation"));
  EXPECT_NEAR(let_through->coverage.extrapolation_deg,
              std::atan(65.0 / 25.0) * 180.0 / std::numbers::pi - 66.0, 1e-9);

  // Within the margin, or a wider margin configured: no refusal, no warning.
  const auto near_shots = simulated_shots(config, truth, 5.0, 67.0, 1.0);
  const auto near = fit_shots(near_shots, config, {truth.breakpoints_deg});
  ASSERT_TRUE(near.has_value()) << near.error();
  EXPECT_TRUE(near->warnings.empty());
  config.control.test_shots.max_extrapolation_deg = 3.0;
  const auto wider = fit_shots(short_shots, config, {truth.breakpoints_deg});
  ASSERT_TRUE(wider.has_value()) << wider.error();
  EXPECT_TRUE(wider->warnings.empty());
}

TEST_F(ShotsFit, RefusesANegativeSlope) {
  truth.slopes = {0.1, 0.2, -0.3, 0.25, 1.1};
  const auto shots = simulated_shots(config, truth, 5.0, 70.0, 1.0);
  const auto fit = fit_shots(shots, config, {truth.breakpoints_deg});
  ASSERT_FALSE(fit.has_value());
  EXPECT_THAT(fit.error(), HasSubstr("fitted slope k3 = -0.3 is negative"));
}

// Of the plot's columns from_px to to_px, the fraction holding the fitted
// curve's blue: all where the curve is solid, only the dashes where it is
// extrapolated. Columns a shot's dot may cover (drawn over the curve) are
// left out; the axis runs 0 to 80 deg over 80 to 880 px.
double curve_columns_fraction(const std::filesystem::path& png, const ShotsFitResult& fit,
                              int from_px, int to_px) {
  const cv::Mat image = cv::imread(png.string());
  int columns = 0;
  int with_curve = 0;
  for (int x = from_px; x < to_px; ++x) {
    bool under_dot = false;
    for (const ShotResidual& shot : fit.shots) {
      under_dot |= std::abs(80.0 + 10.0 * shot.line_of_sight_deg - x) < 7.0;
    }
    if (under_dot) continue;
    ++columns;
    for (int y = 0; y < image.rows; ++y) {
      const cv::Vec3b pixel = image.at<cv::Vec3b>(y, x);  // BGR
      if (pixel[0] > 150 && pixel[1] > 30 && pixel[1] < 130 && pixel[2] < 80) {
        ++with_curve;
        break;
      }
    }
  }
  return columns == 0 ? 0.0 : static_cast<double>(with_curve) / columns;
}

TEST_F(ShotsFit, ThePlotDashesTheCurveWhereItIsExtrapolated) {
  const auto plot = std::filesystem::temp_directory_path() / "firetrack_shots_plot_dashes.png";
  // Both plots run their axis from 0 to 80 deg: 900 px wide, the frame from
  // 80 to 880 px, so 62 to 78 deg is 700 to 860 px (64 to 78 deg: 720 to 860 px).
  ShotsFitOptions allowed{truth.breakpoints_deg};
  allowed.allow_extrapolation = true;
  // Shots every 2 deg leave columns between the dots to look at.
  const auto covered = fit_shots(simulated_shots(config, truth, 5.0, 79.0, 2.0), config, allowed);
  ASSERT_TRUE(covered.has_value()) << covered.error();
  ASSERT_TRUE(write_fit_plot(*covered, plot, 900, 600).has_value());
  EXPECT_EQ(curve_columns_fraction(plot, *covered, 700, 860), 1.0);
  const auto extrapolated =
      fit_shots(simulated_shots(config, truth, 5.0, 63.0, 2.0), config, allowed);
  ASSERT_TRUE(extrapolated.has_value()) << extrapolated.error();
  ASSERT_TRUE(write_fit_plot(*extrapolated, plot, 900, 600).has_value());
  const double dashed = curve_columns_fraction(plot, *extrapolated, 720, 860);
  // Steep there: a gap of 8 px along the curve leaves a column or two empty
  // in each 20 px dash-and-gap period.
  EXPECT_LT(dashed, 0.95);
  EXPECT_GT(dashed, 0.5);
  // Between the shots it is solid.
  EXPECT_EQ(curve_columns_fraction(plot, *extrapolated, 200, 600), 1.0);
  std::filesystem::remove(plot);
}

}  // namespace
}  // namespace firetrack::app::calibration
