#include "firetrack/geometry/compensation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

#include "firetrack/geometry/angles.hpp"

namespace firetrack::geometry {

namespace {

// The share of line-of-sight elevation in segment `segment` (0-based) of
// the continuous form: the basis function of the least-squares fit and of
// the evaluation alike, so both agree by construction.
double segment_extent_deg(std::span<const double> breakpoints_deg, std::size_t segment,
                          double theta2_deg) {
  const double start = breakpoints_deg[segment];
  const bool is_last = segment + 2 == breakpoints_deg.size();
  const double covered = theta2_deg - start;
  if (covered <= 0.0) return 0.0;
  if (is_last) return covered;
  return std::min(covered, breakpoints_deg[segment + 1] - start);
}

using Kind = CompensationProblem::Kind;

std::optional<CompensationProblem> check_breakpoints(std::span<const double> breakpoints_deg) {
  if (breakpoints_deg.size() < 2) return CompensationProblem{.kind = Kind::too_few_breakpoints};
  for (std::size_t i = 0; i < breakpoints_deg.size(); ++i) {
    if (!std::isfinite(breakpoints_deg[i])) {
      return CompensationProblem{.kind = Kind::breakpoint_not_finite, .index = i};
    }
    if (i > 0 && !(breakpoints_deg[i] > breakpoints_deg[i - 1])) {
      return CompensationProblem{.kind = Kind::breakpoints_not_increasing, .index = i};
    }
  }
  return std::nullopt;
}

}  // namespace

ElevationCompensation::ElevationCompensation(std::vector<double> breakpoints_deg,
                                             std::vector<double> slopes)
    : breakpoints_deg_(std::move(breakpoints_deg)), slopes_(std::move(slopes)) {}

const char* name(CompensationProblem::Kind kind) {
  switch (kind) {
    case Kind::too_few_breakpoints:
      return "too_few_breakpoints";
    case Kind::breakpoint_not_finite:
      return "breakpoint_not_finite";
    case Kind::breakpoints_not_increasing:
      return "breakpoints_not_increasing";
    case Kind::slope_count_wrong:
      return "slope_count_wrong";
    case Kind::slope_not_finite:
      return "slope_not_finite";
    case Kind::height_not_positive:
      return "height_not_positive";
    case Kind::no_shots:
      return "no_shots";
    case Kind::shot_not_valid:
      return "shot_not_valid";
    case Kind::segment_without_shot:
      return "segment_without_shot";
    case Kind::slopes_not_determined:
      return "slopes_not_determined";
    case Kind::search_not_valid:
      return "search_not_valid";
    case Kind::breakpoint_is_last:
      return "breakpoint_is_last";
    case Kind::breakpoint_missing:
      return "breakpoint_missing";
    case Kind::segment_crowded:
      return "segment_crowded";
    case Kind::breakpoint_without_room:
      return "breakpoint_without_room";
  }
  return "?";
}

std::vector<double> ElevationCompensation::default_breakpoints_deg() {
  return {35.0, 50.0, 55.0, 60.0, 65.0};
}

Expected<ElevationCompensation, CompensationProblem> ElevationCompensation::create(
    std::vector<double> breakpoints_deg, std::vector<double> slopes) {
  if (const auto problem = check_breakpoints(breakpoints_deg)) return unexpected(*problem);
  if (slopes.size() + 1 != breakpoints_deg.size()) {
    return unexpected(CompensationProblem{.kind = Kind::slope_count_wrong,
                                          .count = slopes.size(),
                                          .expected = breakpoints_deg.size() - 1});
  }
  for (std::size_t i = 0; i < slopes.size(); ++i) {
    if (!std::isfinite(slopes[i])) {
      return unexpected(CompensationProblem{.kind = Kind::slope_not_finite, .index = i});
    }
  }
  return ElevationCompensation(std::move(breakpoints_deg), std::move(slopes));
}

double ElevationCompensation::compensation_deg(double line_of_sight_theta2_deg) const {
  double total_deg = 0.0;
  for (std::size_t segment = 0; segment < slopes_.size(); ++segment) {
    total_deg +=
        slopes_[segment] * segment_extent_deg(breakpoints_deg_, segment, line_of_sight_theta2_deg);
  }
  return total_deg;
}

double ElevationCompensation::printed_form_deg(double line_of_sight_theta2_deg) const {
  for (std::size_t segment = 0; segment < slopes_.size(); ++segment) {
    if (line_of_sight_theta2_deg >= breakpoints_deg_[segment] &&
        line_of_sight_theta2_deg < breakpoints_deg_[segment + 1]) {
      return slopes_[segment] * (line_of_sight_theta2_deg - breakpoints_deg_[segment]);
    }
  }
  return 0.0;
}

Expected<CompensationFit, CompensationProblem> fit_compensation_slopes(
    std::span<const CompensationShot> shots, double height_m,
    std::span<const double> breakpoints_deg) {
  if (const auto problem = check_breakpoints(breakpoints_deg)) return unexpected(*problem);
  if (!(height_m > 0.0) || !std::isfinite(height_m)) {
    return unexpected(CompensationProblem{.kind = Kind::height_not_positive});
  }
  if (shots.empty()) return unexpected(CompensationProblem{.kind = Kind::no_shots});
  const std::size_t segment_count = breakpoints_deg.size() - 1;
  const auto shot_count = static_cast<Eigen::Index>(shots.size());
  Eigen::MatrixXd basis(shot_count, static_cast<Eigen::Index>(segment_count));
  Eigen::VectorXd needed_deg(shot_count);
  for (Eigen::Index row = 0; row < shot_count; ++row) {
    const CompensationShot& shot = shots[static_cast<std::size_t>(row)];
    if (!std::isfinite(shot.command_theta2_deg) || !std::isfinite(shot.landing_range_m) ||
        shot.landing_range_m < 0.0) {
      return unexpected(CompensationProblem{.kind = Kind::shot_not_valid,
                                            .index = static_cast<std::size_t>(row)});
    }
    const double line_of_sight_deg =
        degrees_from_radians(std::atan(shot.landing_range_m / height_m));
    needed_deg(row) = shot.command_theta2_deg - line_of_sight_deg;
    for (std::size_t segment = 0; segment < segment_count; ++segment) {
      basis(row, static_cast<Eigen::Index>(segment)) =
          segment_extent_deg(breakpoints_deg, segment, line_of_sight_deg);
    }
  }
  // A segment's slope is determined only by shots that reach into it; the
  // fit refuses rather than inventing a slope for an empty segment.
  for (std::size_t segment = 0; segment < segment_count; ++segment) {
    if (basis.col(static_cast<Eigen::Index>(segment)).cwiseAbs().maxCoeff() <= 0.0) {
      return unexpected(CompensationProblem{.kind = Kind::segment_without_shot,
                                            .index = segment,
                                            .segment = segment,
                                            .from_deg = breakpoints_deg[segment]});
    }
  }
  const auto decomposition = basis.colPivHouseholderQr();
  if (decomposition.rank() < static_cast<Eigen::Index>(segment_count)) {
    return unexpected(CompensationProblem{.kind = Kind::slopes_not_determined});
  }
  const Eigen::VectorXd slopes = decomposition.solve(needed_deg);
  const Eigen::VectorXd residuals = basis * slopes - needed_deg;

  CompensationFit fit;
  fit.slopes.assign(slopes.data(), slopes.data() + slopes.size());
  fit.residuals_deg.assign(residuals.data(), residuals.data() + residuals.size());
  fit.rms_residual_deg = std::sqrt(residuals.squaredNorm() / static_cast<double>(shot_count));
  return fit;
}

}  // namespace firetrack::geometry
