// Elevation compensation (eq 9): validation, the continuous form against the
// printed one, and the least-squares fit of the slopes to test shots.

#include "firetrack/geometry/compensation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace firetrack::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const std::vector<double> kBreakpoints{35.0, 50.0, 55.0, 60.0, 65.0};
const std::vector<double> kSlopes{0.08, 0.15, 0.25, 0.35};

ElevationCompensation paper_compensation() {
  return ElevationCompensation::create(kBreakpoints, kSlopes).value();
}

// Continuous eq 9 written out from its definition, for kBreakpoints.
double expected_compensation_deg(const std::vector<double>& k, double los_deg) {
  double total = 0.0;
  if (los_deg > 35.0) total += k[0] * (std::min(los_deg, 50.0) - 35.0);
  if (los_deg > 50.0) total += k[1] * (std::min(los_deg, 55.0) - 50.0);
  if (los_deg > 55.0) total += k[2] * (std::min(los_deg, 60.0) - 55.0);
  if (los_deg > 60.0) total += k[3] * (los_deg - 60.0);
  return total;
}

// d(compensation)/d(los) inside a segment.
double expected_slope(const std::vector<double>& k, double los_deg) {
  if (los_deg <= 35.0) return 0.0;
  if (los_deg <= 50.0) return k[0];
  if (los_deg <= 55.0) return k[1];
  if (los_deg <= 60.0) return k[2];
  return k[3];
}

using Kind = CompensationProblem::Kind;

void expect_rejected(std::vector<double> breakpoints, std::vector<double> slopes, Kind kind,
                     std::size_t index = 0) {
  const auto created = ElevationCompensation::create(std::move(breakpoints), std::move(slopes));
  ASSERT_FALSE(created.has_value());
  EXPECT_EQ(created.error().kind, kind) << name(created.error().kind);
  EXPECT_EQ(created.error().index, index) << name(created.error().kind);
}

TEST(ElevationCompensation, DefaultsAreThePapersBreakpoints) {
  EXPECT_EQ(ElevationCompensation::default_breakpoints_deg(), kBreakpoints);
}

TEST(ElevationCompensation, CreateRejectsBadBreakpointsAndSlopes) {
  expect_rejected({}, {}, Kind::too_few_breakpoints);
  expect_rejected({35.0}, {}, Kind::too_few_breakpoints);
  expect_rejected({35.0, 35.0}, {0.1}, Kind::breakpoints_not_increasing, 1);
  expect_rejected({35.0, 50.0, 45.0}, {0.1, 0.2}, Kind::breakpoints_not_increasing, 2);
  expect_rejected({35.0, kNan, 55.0}, {0.1, 0.2}, Kind::breakpoint_not_finite, 1);
  expect_rejected({-kInf, 50.0}, {0.1}, Kind::breakpoint_not_finite, 0);
  expect_rejected({35.0, 50.0, kInf}, {0.1, 0.2}, Kind::breakpoint_not_finite, 2);
  expect_rejected({35.0, 50.0, 55.0}, {0.1}, Kind::slope_count_wrong);
  expect_rejected({35.0, 50.0, 55.0}, {0.1, 0.2, 0.3}, Kind::slope_count_wrong);
  expect_rejected({35.0, 50.0, 55.0}, {0.1, kNan}, Kind::slope_not_finite, 1);
  expect_rejected({35.0, 50.0, 55.0}, {kInf, 0.2}, Kind::slope_not_finite, 0);
  EXPECT_TRUE(ElevationCompensation::create({35.0, 50.0}, {0.1}).has_value());
  EXPECT_TRUE(ElevationCompensation::create(kBreakpoints, {-0.1, 0.0, 0.2, 0.3}).has_value());
}

TEST(ElevationCompensation, ContinuousFormMatchesItsDefinition) {
  const ElevationCompensation compensation = paper_compensation();
  for (double los = 0.0; los <= 80.0; los += 0.37) {
    EXPECT_NEAR(compensation.compensation_deg(los), expected_compensation_deg(kSlopes, los), 1e-12)
        << los;
  }
}

TEST(ElevationCompensation, ContinuousAtEveryBreakpoint) {
  const ElevationCompensation compensation = paper_compensation();
  constexpr double eps = 1e-9;
  for (const double b : kBreakpoints) {
    const double below = compensation.compensation_deg(b - eps);
    const double above = compensation.compensation_deg(b + eps);
    // Neither side can differ by more than the steepest slope times 2 eps.
    EXPECT_NEAR(above, below, 2.0 * eps * 0.35 + 1e-12) << b;
    EXPECT_NEAR(compensation.compensation_deg(b), expected_compensation_deg(kSlopes, b), 1e-12);
  }
}

TEST(ElevationCompensation, ZeroBelowTheFirstBreakpoint) {
  const ElevationCompensation compensation = paper_compensation();
  for (const double los : {-20.0, 0.0, 10.0, 34.0, 34.999999, 35.0}) {
    EXPECT_EQ(compensation.compensation_deg(los), 0.0) << los;
  }
  EXPECT_GT(compensation.compensation_deg(35.001), 0.0);
}

// Past 65 the last segment's slope k4 carries on from the value at 65,
// 15 k1 + 5 k2 + 5 k3 + 5 k4.
TEST(ElevationCompensation, LastSlopeContinuesPastTheLastBreakpoint) {
  const ElevationCompensation compensation = paper_compensation();
  const double at_65 = 15.0 * 0.08 + 5.0 * 0.15 + 5.0 * 0.25 + 5.0 * 0.35;
  EXPECT_NEAR(compensation.compensation_deg(65.0), at_65, 1e-12);
  for (const double extra : {0.5, 3.0, 10.0, 25.0}) {
    EXPECT_NEAR(compensation.compensation_deg(65.0 + extra), at_65 + 0.35 * extra, 1e-12);
  }
}

// Eq 9 as printed restarts each segment from zero: just below 50 it gives
// 15 k1, at 50 nothing; past 65 it has no case at all.
TEST(ElevationCompensation, PrintedFormJumpsAtBreakpoints) {
  const ElevationCompensation compensation = paper_compensation();
  constexpr double eps = 1e-9;
  EXPECT_NEAR(compensation.printed_form_deg(50.0 - eps), 15.0 * 0.08, 1e-6);
  EXPECT_EQ(compensation.printed_form_deg(50.0), 0.0);
  EXPECT_NEAR(compensation.printed_form_deg(55.0 - eps), 5.0 * 0.15, 1e-6);
  EXPECT_EQ(compensation.printed_form_deg(55.0), 0.0);
  EXPECT_NEAR(compensation.printed_form_deg(60.0 - eps), 5.0 * 0.25, 1e-6);
  EXPECT_NEAR(compensation.printed_form_deg(65.0 - eps), 5.0 * 0.35, 1e-6);
  EXPECT_EQ(compensation.printed_form_deg(65.0), 0.0);
  EXPECT_EQ(compensation.printed_form_deg(70.0), 0.0);
  EXPECT_EQ(compensation.printed_form_deg(20.0), 0.0);
  // On the first segment both forms agree; after it they differ.
  EXPECT_NEAR(compensation.printed_form_deg(42.0), compensation.compensation_deg(42.0), 1e-12);
  EXPECT_NEAR(compensation.printed_form_deg(52.0), 2.0 * 0.15, 1e-12);
  EXPECT_NEAR(compensation.compensation_deg(52.0), 15.0 * 0.08 + 2.0 * 0.15, 1e-12);
}

// Synthetic test shots from a 25 m pivot: a fire seen at line of sight
// `los` needed compensation c(los), so the shot was commanded at los + c(los)
// and landed H tan(los) away, measured with Gaussian noise.
std::vector<CompensationShot> synthetic_shots(double height_m, double range_noise_m, double los_min,
                                              double los_max, double los_step) {
  std::mt19937 generator(20240611u);
  std::normal_distribution<double> noise(0.0, range_noise_m);
  std::vector<CompensationShot> shots;
  for (double los = los_min; los <= los_max + 1e-9; los += los_step) {
    const double range = height_m * std::tan(los * kDeg);
    shots.push_back({los + expected_compensation_deg(kSlopes, los),
                     range + (range_noise_m > 0.0 ? noise(generator) : 0.0)});
  }
  return shots;
}

TEST(CompensationFit, RecoversExactSlopesFromNoiseFreeShots) {
  const auto shots = synthetic_shots(25.0, 0.0, 30.0, 68.0, 1.0);
  const auto fit = fit_compensation_slopes(shots, 25.0, kBreakpoints);
  ASSERT_TRUE(fit.has_value()) << name(fit.error().kind);
  ASSERT_EQ(fit->slopes.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(fit->slopes[i], kSlopes[i], 1e-9) << i;
  ASSERT_EQ(fit->residuals_deg.size(), shots.size());
  EXPECT_LT(fit->rms_residual_deg, 1e-9);
}

// The tolerance is the fit's own standard error, computed here from the
// least-squares covariance. A range error n at range r moves the observed
// line of sight by n H / (H^2 + r^2) radians; the needed compensation, command
// minus that line of sight, then errs by (1 + c'(los)) times as much, since
// the basis is evaluated at the observed line of sight too. With these errors
// as the per-shot standard deviations s_i, cov(k) = (A'A)^-1 A' diag(s^2) A
// (A'A)^-1. Four standard errors bound each slope (the seed is fixed, so the
// result is deterministic; 4 sigma keeps the test independent of the seed).
// The model was checked while writing this test: over 2000 seeds the slope
// errors divided by these standard errors had means within 0.04 of 0 and
// standard deviations 0.97 to 1.00.
TEST(CompensationFit, RecoversKnownSlopesFromNoisyShotsWithinFourStandardErrors) {
  constexpr double height = 25.0;
  constexpr double range_noise = 0.10;  // metres, one standard deviation
  const auto shots = synthetic_shots(height, range_noise, 30.0, 68.0, 0.25);
  const auto fit = fit_compensation_slopes(shots, height, kBreakpoints);
  ASSERT_TRUE(fit.has_value()) << name(fit.error().kind);

  const auto n = static_cast<Eigen::Index>(shots.size());
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(n, 4);
  Eigen::VectorXd variance(n);
  Eigen::Index row = 0;
  for (double los = 30.0; los <= 68.0 + 1e-9; los += 0.25, ++row) {
    basis(row, 0) = std::clamp(los - 35.0, 0.0, 15.0);
    basis(row, 1) = std::clamp(los - 50.0, 0.0, 5.0);
    basis(row, 2) = std::clamp(los - 55.0, 0.0, 5.0);
    basis(row, 3) = std::max(los - 60.0, 0.0);
    const double range = height * std::tan(los * kDeg);
    const double los_error_deg = range_noise * height / (height * height + range * range) / kDeg;
    const double sd = (1.0 + expected_slope(kSlopes, los)) * los_error_deg;
    variance(row) = sd * sd;
  }
  ASSERT_EQ(row, n);
  const Eigen::MatrixXd normal_inverse = (basis.transpose() * basis).inverse();
  const Eigen::MatrixXd covariance =
      normal_inverse * basis.transpose() * variance.asDiagonal() * basis * normal_inverse;
  for (Eigen::Index i = 0; i < 4; ++i) {
    const double standard_error = std::sqrt(covariance(i, i));
    // The test must be able to tell neighbouring slopes (0.07 to 0.10 apart)
    // apart, or it proves nothing.
    ASSERT_LT(4.0 * standard_error, 0.035) << i;
    EXPECT_NEAR(fit->slopes[static_cast<std::size_t>(i)], kSlopes[static_cast<std::size_t>(i)],
                4.0 * standard_error)
        << "slope k" << i + 1;
  }
  // The residuals are the shot noise: their rms is about the rms of s_i
  // (four fitted parameters take little of it).
  const double expected_rms = std::sqrt(variance.mean());
  EXPECT_GT(fit->rms_residual_deg, 0.7 * expected_rms);
  EXPECT_LT(fit->rms_residual_deg, 1.3 * expected_rms);
}

// One shot commanded a degree higher than its fire needed: its residual,
// fitted minus observed, is negative, and the rms is that of the residuals.
TEST(CompensationFit, ResidualsAreFittedMinusObserved) {
  auto shots = synthetic_shots(25.0, 0.0, 30.0, 68.0, 1.0);
  const std::size_t odd = 20;  // line of sight 50 degrees
  shots[odd].command_theta2_deg += 1.0;
  const auto fit = fit_compensation_slopes(shots, 25.0, kBreakpoints);
  ASSERT_TRUE(fit.has_value()) << name(fit.error().kind);
  EXPECT_LT(fit->residuals_deg[odd], -0.5);
  double sum_of_squares = 0.0;
  for (const double residual : fit->residuals_deg) sum_of_squares += residual * residual;
  EXPECT_NEAR(fit->rms_residual_deg, std::sqrt(sum_of_squares / static_cast<double>(shots.size())),
              1e-12);
}

TEST(CompensationFit, RefusesWhenASegmentHasNoShot) {
  // Nothing beyond 60 degrees: k4 is undetermined.
  const auto short_shots = synthetic_shots(25.0, 0.0, 30.0, 59.5, 0.5);
  const auto missing_last = fit_compensation_slopes(short_shots, 25.0, kBreakpoints);
  ASSERT_FALSE(missing_last.has_value());
  EXPECT_EQ(missing_last.error().kind, Kind::segment_without_shot);
  EXPECT_EQ(missing_last.error().segment, 3u);
  EXPECT_EQ(missing_last.error().from_deg, 60.0);
  // Nothing beyond 35 degrees: k1 first.
  const auto near_shots = synthetic_shots(25.0, 0.0, 10.0, 34.0, 1.0);
  const auto missing_all = fit_compensation_slopes(near_shots, 25.0, kBreakpoints);
  ASSERT_FALSE(missing_all.has_value());
  EXPECT_EQ(missing_all.error().kind, Kind::segment_without_shot);
  EXPECT_EQ(missing_all.error().segment, 0u);
}

TEST(CompensationFit, RefusesBadInput) {
  const auto shots = synthetic_shots(25.0, 0.0, 30.0, 68.0, 1.0);
  EXPECT_EQ(fit_compensation_slopes({}, 25.0, kBreakpoints).error().kind, Kind::no_shots);
  for (const double height_m : {0.0, -25.0, kNan}) {
    EXPECT_EQ(fit_compensation_slopes(shots, height_m, kBreakpoints).error().kind,
              Kind::height_not_positive)
        << height_m;
  }
  const std::vector<double> bad_breakpoints{35.0, 30.0};
  EXPECT_EQ(fit_compensation_slopes(shots, 25.0, bad_breakpoints).error().kind,
            Kind::breakpoints_not_increasing);
  for (const CompensationShot bad :
       {CompensationShot{kNan, 30.0}, CompensationShot{50.0, kInf}, CompensationShot{50.0, -1.0}}) {
    std::vector<CompensationShot> with_bad = shots;
    with_bad.insert(with_bad.begin() + 3, bad);
    const auto fit = fit_compensation_slopes(with_bad, 25.0, kBreakpoints);
    ASSERT_FALSE(fit.has_value());
    EXPECT_EQ(fit.error().kind, Kind::shot_not_valid);
    EXPECT_EQ(fit.error().index, 3u);
  }
}

}  // namespace
}  // namespace firetrack::geometry
