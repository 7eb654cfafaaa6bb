#pragma once
// How well test shots cover the compensation they are fitted to: per
// segment of eq 9 the shots whose line of sight falls in it, their spread
// and residuals, and how far the highest shot's line of sight falls short
// of the monitoring radius's, atan(radius / H), past which the last slope
// is extrapolated. fit_shots refuses by these figures (too few shots in a
// segment, too much extrapolation); firetrack-calibrate prints them.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace firetrack::app::calibration {

struct ShotResidual;

// A slope rests on no fewer shots than this in its segment, so that one bad
// shot shows in the residuals instead of setting the slope.
inline constexpr int kMinShotsPerSegment = 2;

struct SegmentCoverage {
  double from_deg = 0.0;           // line of sight where the segment starts
  std::optional<double> to_deg;    // where it ends; none for the last, which runs on
  std::vector<std::size_t> shots;  // 0-based indices of the shots whose line of sight is in it
  double lowest_deg = 0.0;         // the lowest and highest of those lines of sight
  double highest_deg = 0.0;
  double spread_deg = 0.0;  // highest minus lowest
  // Over the segment's shots, once fitted (zero before).
  double rms_residual_deg = 0.0;
  double rms_residual_m = 0.0;
  double max_abs_residual_m = 0.0;
};

struct ShotsCoverage {
  std::vector<SegmentCoverage> segments;  // one per slope
  std::size_t highest_shot = 0;  // 0-based index of the shot with the highest line of sight
  double highest_line_of_sight_deg = 0.0;
  double monitoring_radius_m = 0.0;
  double radius_line_of_sight_deg = 0.0;  // atan(monitoring radius / H)
  // How far past the highest shot the fit must reach to cover the radius
  // (zero where a shot reaches it), and the configured limit.
  double extrapolation_deg = 0.0;
  double max_extrapolation_deg = 0.0;
};

// Which slope governs a line of sight: segment i spans breakpoints i to
// i + 1, the last one continues without end; below the first, none (-1).
int segment_of(const std::vector<double>& breakpoints_deg, double line_of_sight_deg);

// The shots' lines of sight (eq 8, degrees) sorted into the breakpoints'
// segments; no residuals yet. breakpoints_deg: at least two, increasing.
ShotsCoverage shots_coverage(const std::vector<double>& breakpoints_deg,
                             const std::vector<double>& line_of_sight_deg, double height_m,
                             double monitoring_radius_m, double max_extrapolation_deg);

// Fills each segment's residuals from the fitted shots (same order as the
// lines of sight given above).
void add_residuals(ShotsCoverage& coverage, const std::vector<ShotResidual>& shots);

// Why the coverage cannot carry a fit, naming the segment and its shots
// (numbered from 1, as the shots file numbers them), or empty: a segment
// with fewer than kMinShotsPerSegment shots.
std::string thin_segment_problem(const ShotsCoverage& coverage);
// The extrapolation past the highest shot beyond the configured margin, or
// empty.
std::string extrapolation_problem(const ShotsCoverage& coverage);

}  // namespace firetrack::app::calibration
