// The shots' coverage of eq 9's segments and of the monitoring radius, and
// the refusals it grounds (docs/commissioning-shots.md, "Coverage").

#include "firetrack/app/calibration/shots_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "firetrack/app/calibration/shots_fit.hpp"
#include "firetrack/geometry/angles.hpp"

namespace firetrack::app::calibration {

namespace {

std::string segment_name(const ShotsCoverage& coverage, std::size_t segment) {
  const SegmentCoverage& covered = coverage.segments[segment];
  std::ostringstream name;
  name << "segment " << segment + 1 << " (slope k" << segment + 1 << ", line of sight "
       << covered.from_deg;
  if (covered.to_deg) {
    name << " to " << *covered.to_deg << " deg)";
  } else {
    name << " deg and beyond)";
  }
  return name.str();
}

}  // namespace

int segment_of(const std::vector<double>& breakpoints_deg, double line_of_sight_deg) {
  const int segment_count = static_cast<int>(breakpoints_deg.size()) - 1;
  if (line_of_sight_deg < breakpoints_deg.front()) return -1;
  for (int segment = 0; segment + 1 < segment_count; ++segment) {
    if (line_of_sight_deg < breakpoints_deg[static_cast<std::size_t>(segment) + 1]) return segment;
  }
  return segment_count - 1;
}

ShotsCoverage shots_coverage(const std::vector<double>& breakpoints_deg,
                             const std::vector<double>& line_of_sight_deg, double height_m,
                             double monitoring_radius_m, double max_extrapolation_deg) {
  ShotsCoverage coverage;
  const std::size_t segment_count = breakpoints_deg.size() - 1;
  for (std::size_t segment = 0; segment < segment_count; ++segment) {
    SegmentCoverage covered;
    covered.from_deg = breakpoints_deg[segment];
    if (segment + 1 < segment_count) covered.to_deg = breakpoints_deg[segment + 1];
    coverage.segments.push_back(covered);
  }
  for (std::size_t shot = 0; shot < line_of_sight_deg.size(); ++shot) {
    const double sight_deg = line_of_sight_deg[shot];
    if (shot == 0 || sight_deg > coverage.highest_line_of_sight_deg) {
      coverage.highest_shot = shot;
      coverage.highest_line_of_sight_deg = sight_deg;
    }
    const int segment = segment_of(breakpoints_deg, sight_deg);
    if (segment < 0) continue;
    SegmentCoverage& covered = coverage.segments[static_cast<std::size_t>(segment)];
    if (covered.shots.empty()) {
      covered.lowest_deg = sight_deg;
      covered.highest_deg = sight_deg;
    }
    covered.lowest_deg = std::min(covered.lowest_deg, sight_deg);
    covered.highest_deg = std::max(covered.highest_deg, sight_deg);
    covered.spread_deg = covered.highest_deg - covered.lowest_deg;
    covered.shots.push_back(shot);
  }
  coverage.monitoring_radius_m = monitoring_radius_m;
  // Eq 8 from the pivot height, as the aim solver sees a fire at the radius.
  coverage.radius_line_of_sight_deg =
      geometry::degrees_from_radians(std::atan(monitoring_radius_m / height_m));
  coverage.extrapolation_deg =
      std::max(0.0, coverage.radius_line_of_sight_deg - coverage.highest_line_of_sight_deg);
  coverage.max_extrapolation_deg = max_extrapolation_deg;
  return coverage;
}

void add_residuals(ShotsCoverage& coverage, const std::vector<ShotResidual>& shots) {
  for (SegmentCoverage& covered : coverage.segments) {
    double sum_squares_deg = 0.0;
    double sum_squares_m = 0.0;
    covered.max_abs_residual_m = 0.0;
    for (const std::size_t shot : covered.shots) {
      sum_squares_deg += shots[shot].residual_deg * shots[shot].residual_deg;
      sum_squares_m += shots[shot].residual_m * shots[shot].residual_m;
      covered.max_abs_residual_m =
          std::max(covered.max_abs_residual_m, std::abs(shots[shot].residual_m));
    }
    const auto count = static_cast<double>(std::max<std::size_t>(covered.shots.size(), 1));
    covered.rms_residual_deg = std::sqrt(sum_squares_deg / count);
    covered.rms_residual_m = std::sqrt(sum_squares_m / count);
  }
}

std::string thin_segment_problem(const ShotsCoverage& coverage) {
  for (std::size_t segment = 0; segment < coverage.segments.size(); ++segment) {
    const SegmentCoverage& covered = coverage.segments[segment];
    if (static_cast<int>(covered.shots.size()) >= kMinShotsPerSegment) continue;
    std::ostringstream message;
    message << segment_name(coverage, segment);
    if (covered.shots.empty()) {
      message << " has no shot";
    } else {
      message << " has only 1 shot (shot " << covered.shots.front() + 1 << ", line of sight "
              << covered.lowest_deg << " deg)";
    }
    message << "; a slope needs at least " << kMinShotsPerSegment
            << " shots in its segment, so that one bad shot shows in the residuals instead of "
               "setting the slope: add shots there or drop the breakpoint (--breakpoints)";
    return message.str();
  }
  return {};
}

std::string extrapolation_problem(const ShotsCoverage& coverage) {
  if (!(coverage.extrapolation_deg > coverage.max_extrapolation_deg)) return {};
  std::ostringstream message;
  message << "the highest shot (shot " << coverage.highest_shot + 1 << ") has a line of sight of "
          << coverage.highest_line_of_sight_deg << " deg, " << coverage.extrapolation_deg
          << " deg short of the monitoring radius's " << coverage.radius_line_of_sight_deg
          << " deg (atan(" << coverage.monitoring_radius_m
          << " m / H)): the last slope would be extrapolated that far past the shots, more than "
             "control.test_shots.max_extrapolation_deg = "
          << coverage.max_extrapolation_deg
          << " deg allows; add shots out to the monitoring radius (where no elevation reaches "
             "it, the jet falls short of robot.monitoring_radius_m: docs/reach.md), or pass "
             "--allow-extrapolation to take the fit as it is";
  return message.str();
}

}  // namespace firetrack::app::calibration
