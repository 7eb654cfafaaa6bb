#include "firetrack/geometry/compensation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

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

std::string check_breakpoints(std::span<const double> breakpoints_deg) {
  if (breakpoints_deg.size() < 2) return "needs at least two breakpoints";
  for (std::size_t i = 0; i < breakpoints_deg.size(); ++i) {
    if (!std::isfinite(breakpoints_deg[i])) {
      return "breakpoint " + std::to_string(i + 1) + " is not finite";
    }
    if (i > 0 && !(breakpoints_deg[i] > breakpoints_deg[i - 1])) {
      return "breakpoints must increase strictly (breakpoint " + std::to_string(i + 1) + ")";
    }
  }
  return {};
}

}  // namespace

ElevationCompensation::ElevationCompensation(std::vector<double> breakpoints_deg,
                                             std::vector<double> slopes)
    : breakpoints_deg_(std::move(breakpoints_deg)), slopes_(std::move(slopes)) {}

std::vector<double> ElevationCompensation::default_breakpoints_deg() {
  return {35.0, 50.0, 55.0, 60.0, 65.0};
}

Expected<ElevationCompensation, std::string> ElevationCompensation::create(
    std::vector<double> breakpoints_deg, std::vector<double> slopes) {
  if (std::string problem = check_breakpoints(breakpoints_deg); !problem.empty()) {
    return unexpected(problem);
  }
  if (slopes.size() + 1 != breakpoints_deg.size()) {
    std::ostringstream message;
    message << "needs one slope fewer than breakpoints (" << breakpoints_deg.size()
            << " breakpoints, " << slopes.size() << " slopes)";
    return unexpected(message.str());
  }
  for (std::size_t i = 0; i < slopes.size(); ++i) {
    if (!std::isfinite(slopes[i]))
      return unexpected("slope k" + std::to_string(i + 1) + " is not finite");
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

Expected<CompensationFit, std::string> fit_compensation_slopes(
    std::span<const CompensationShot> shots, double height_m,
    std::span<const double> breakpoints_deg) {
  if (std::string problem = check_breakpoints(breakpoints_deg); !problem.empty()) {
    return unexpected(problem);
  }
  if (!(height_m > 0.0) || !std::isfinite(height_m))
    return unexpected(std::string("height must be positive"));
  if (shots.empty()) return unexpected(std::string("no shots to fit"));
  const std::size_t segment_count = breakpoints_deg.size() - 1;
  const auto shot_count = static_cast<Eigen::Index>(shots.size());
  Eigen::MatrixXd basis(shot_count, static_cast<Eigen::Index>(segment_count));
  Eigen::VectorXd needed_deg(shot_count);
  for (Eigen::Index row = 0; row < shot_count; ++row) {
    const CompensationShot& shot = shots[static_cast<std::size_t>(row)];
    if (!std::isfinite(shot.command_theta2_deg) || !std::isfinite(shot.landing_range_m) ||
        shot.landing_range_m < 0.0) {
      return unexpected("shot " + std::to_string(row + 1) + " has a non-finite or negative value");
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
      std::ostringstream message;
      message << "no shot lands with a line of sight beyond " << breakpoints_deg[segment]
              << " deg, so slope k" << (segment + 1) << " cannot be determined";
      return unexpected(message.str());
    }
  }
  const auto decomposition = basis.colPivHouseholderQr();
  if (decomposition.rank() < static_cast<Eigen::Index>(segment_count)) {
    return unexpected(std::string("the shots do not determine every slope (rank deficient)"));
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
