// Eq 9's breakpoints fitted with its slopes: shots from a known compensation
// whose slope changes where the starting breakpoints do not say.

#include "firetrack/geometry/compensation_breakpoints.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace firetrack::geometry {
namespace {

constexpr double kHeightM = 20.0;
constexpr double kDeg = std::numbers::pi / 180.0;

// Shots whose landing lies exactly on each line of sight from first_deg to
// last_deg, commanded as `truth` compensates; range noise from a fixed seed.
std::vector<CompensationShot> shots_of(const ElevationCompensation& truth, double first_deg,
                                       double last_deg, double step_deg, double noise_m = 0.0) {
  std::mt19937 random(2026);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<CompensationShot> shots;
  for (double sight_deg = first_deg; sight_deg <= last_deg + 1e-9; sight_deg += step_deg) {
    double range_m = kHeightM * std::tan(sight_deg * kDeg);
    if (noise_m > 0.0) range_m += noise_m * noise(random);
    shots.push_back({sight_deg + truth.compensation_deg(sight_deg), range_m});
  }
  return shots;
}

const ElevationCompensation& site_truth() {
  static const ElevationCompensation truth =
      ElevationCompensation::create({30.0, 44.0, 58.0, 75.0}, {0.1, 0.4, 0.9}).value();
  return truth;
}

TEST(CompensationBreakpoints, NoiseFreeShotsPlaceTheFreeBreakpointsWhereTheSlopeChanges) {
  const auto shots = shots_of(site_truth(), 20.0, 70.0, 1.0);
  const std::vector<double> start{30.0, 50.0, 55.0, 75.0};
  const auto fit = fit_compensation_breakpoints(shots, kHeightM, start, {.free_indices = {1, 2}});
  ASSERT_TRUE(fit) << name(fit.error().kind);
  EXPECT_NEAR(fit->breakpoints_deg[1], 44.0, 0.05);
  EXPECT_NEAR(fit->breakpoints_deg[2], 58.0, 0.05);
  // The held ones stay exactly where they were.
  EXPECT_EQ(fit->breakpoints_deg[0], 30.0);
  EXPECT_EQ(fit->breakpoints_deg[3], 75.0);
  ASSERT_EQ(fit->fit.slopes.size(), 3U);
  EXPECT_NEAR(fit->fit.slopes[0], 0.1, 1e-3);
  EXPECT_NEAR(fit->fit.slopes[1], 0.4, 1e-3);
  EXPECT_NEAR(fit->fit.slopes[2], 0.9, 1e-3);
  EXPECT_LT(fit->fit.rms_residual_deg, 1e-3);
  // At the paper-like start the slopes alone could not follow the curve.
  EXPECT_GT(fit->start_rms_residual_deg, 20.0 * fit->fit.rms_residual_deg);
}

TEST(CompensationBreakpoints, TheFirstBreakpointIsWhereCompensationStarts) {
  const auto shots = shots_of(site_truth(), 20.0, 70.0, 1.0);
  const std::vector<double> start{36.0, 44.0, 58.0, 75.0};
  const auto fit = fit_compensation_breakpoints(shots, kHeightM, start, {.free_indices = {0}});
  ASSERT_TRUE(fit) << name(fit.error().kind);
  EXPECT_NEAR(fit->breakpoints_deg[0], 30.0, 0.05);
}

TEST(CompensationBreakpoints, NoisyShotsStillFindTheBreakpointsToADegree) {
  const auto shots = shots_of(site_truth(), 20.0, 70.0, 0.5, 0.05);
  const std::vector<double> start{30.0, 50.0, 55.0, 75.0};
  const auto fit = fit_compensation_breakpoints(shots, kHeightM, start, {.free_indices = {1, 2}});
  ASSERT_TRUE(fit) << name(fit.error().kind);
  EXPECT_NEAR(fit->breakpoints_deg[1], 44.0, 1.0);
  EXPECT_NEAR(fit->breakpoints_deg[2], 58.0, 1.0);
  EXPECT_LE(fit->fit.rms_residual_deg, fit->start_rms_residual_deg);
}

TEST(CompensationBreakpoints, FreeBreakpointsKeepTheirGapAndOrder) {
  const auto shots = shots_of(site_truth(), 20.0, 70.0, 1.0);
  // Three free breakpoints for two kinks: one of them has nothing to find
  // and may go anywhere, but never closer than the gap to a neighbour.
  const std::vector<double> start{30.0, 40.0, 43.0, 46.0, 58.0, 75.0};
  const auto fit = fit_compensation_breakpoints(shots, kHeightM, start,
                                                {.free_indices = {1, 2, 3}, .min_gap_deg = 2.0});
  ASSERT_TRUE(fit) << name(fit.error().kind);
  for (std::size_t i = 1; i < fit->breakpoints_deg.size(); ++i) {
    EXPECT_GE(fit->breakpoints_deg[i] - fit->breakpoints_deg[i - 1], 2.0 - 1e-9) << i;
  }
  EXPECT_LT(fit->fit.rms_residual_deg, fit->start_rms_residual_deg);
}

TEST(CompensationBreakpoints, RefusesABreakpointWithNoRoomBetweenItsNeighbours) {
  const auto shots = shots_of(site_truth(), 20.0, 70.0, 1.0);
  const std::vector<double> start{30.0, 44.0, 45.0, 47.0, 75.0};
  const auto fit = fit_compensation_breakpoints(
      shots, kHeightM, start,
      {.free_indices = {2}, .min_gap_deg = 2.0, .min_shots_per_segment = 1});
  ASSERT_FALSE(fit);
  EXPECT_EQ(fit.error().kind, CompensationProblem::Kind::breakpoint_without_room);
  EXPECT_EQ(fit.error().index, 2u);
  EXPECT_EQ(fit.error().gap_deg, 2.0);
}

TEST(CompensationBreakpoints, RefusesTheLastBreakpointAndOneThatDoesNotExist) {
  const auto shots = shots_of(site_truth(), 20.0, 70.0, 1.0);
  const std::vector<double> start{30.0, 50.0, 55.0, 75.0};
  const auto last = fit_compensation_breakpoints(shots, kHeightM, start, {.free_indices = {3}});
  ASSERT_FALSE(last);
  EXPECT_EQ(last.error().kind, CompensationProblem::Kind::breakpoint_is_last);
  EXPECT_EQ(last.error().index, 3u);
  const auto missing = fit_compensation_breakpoints(shots, kHeightM, start, {.free_indices = {7}});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().kind, CompensationProblem::Kind::breakpoint_missing);
  EXPECT_EQ(missing.error().index, 7u);
}

TEST(CompensationBreakpoints, RefusesAFreeBreakpointWithTooFewShotsBesideIt) {
  // Shots only up to 55 degrees: the segment from 54.5 on holds one.
  const auto shots = shots_of(site_truth(), 20.0, 55.0, 1.0);
  const std::vector<double> start{30.0, 45.0, 54.5, 75.0};
  const auto fit = fit_compensation_breakpoints(shots, kHeightM, start, {.free_indices = {2}});
  ASSERT_FALSE(fit);
  const CompensationProblem& crowded = fit.error();
  EXPECT_EQ(crowded.kind, CompensationProblem::Kind::segment_crowded) << name(crowded.kind);
  EXPECT_EQ(crowded.index, 2u);    // the free breakpoint, 54.5 deg
  EXPECT_EQ(crowded.segment, 2u);  // from 54.5 deg on
  EXPECT_EQ(crowded.count, 1u);
  EXPECT_EQ(crowded.expected, 2u);
  EXPECT_EQ(crowded.from_deg, 54.5);
  EXPECT_TRUE(std::isinf(crowded.to_deg));
}

TEST(CompensationBreakpoints, WithNoneFreeItIsTheSlopesFitAlone) {
  const auto shots = shots_of(site_truth(), 20.0, 70.0, 1.0);
  const std::vector<double> start{30.0, 50.0, 55.0, 75.0};
  const auto fit = fit_compensation_breakpoints(shots, kHeightM, start, {});
  const auto slopes = fit_compensation_slopes(shots, kHeightM, start);
  ASSERT_TRUE(fit) << name(fit.error().kind);
  ASSERT_TRUE(slopes) << name(slopes.error().kind);
  EXPECT_EQ(fit->breakpoints_deg, start);
  EXPECT_EQ(fit->fit.slopes, slopes->slopes);
  EXPECT_EQ(fit->fit.rms_residual_deg, fit->start_rms_residual_deg);
}

TEST(CompensationBreakpoints, RefusesWhatTheSlopesFitRefuses) {
  const std::vector<CompensationShot> none;
  const std::vector<double> start{30.0, 50.0, 75.0};
  const auto fit = fit_compensation_breakpoints(none, kHeightM, start, {.free_indices = {1}});
  ASSERT_FALSE(fit);
  EXPECT_EQ(fit.error().kind, CompensationProblem::Kind::no_shots);
}

}  // namespace
}  // namespace firetrack::geometry
