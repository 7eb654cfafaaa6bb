#pragma once
// Elevation compensation (paper eq 9): how much to raise the nozzle above
// the line of sight to the fire so that the falling jet lands on it.
//
// As printed, eq 9 restarts every segment from zero (just below 50 degrees
// it gives 15 k1, at 50 it gives 0). Here it is continuous and piecewise
// linear: each segment starts from the previous segment's end value, and the
// last slope continues past the last breakpoint.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "firetrack/common/expected.hpp"

namespace firetrack::geometry {

// Why a compensation cannot be built or fitted, as facts: the application
// phrases them (app/calibration/compensation_messages.hpp). Indices are
// 0-based; breakpoint, slope, segment and shot numbers for people are one
// more.
struct CompensationProblem {
  enum class Kind {
    too_few_breakpoints,         // fewer than two
    breakpoint_not_finite,       // index: the breakpoint
    breakpoints_not_increasing,  // index: the first not above the one before
    slope_count_wrong,           // count: slopes given, expected: breakpoints - 1
    slope_not_finite,            // index: the slope
    height_not_positive,
    no_shots,
    shot_not_valid,          // index: the shot (a non-finite or negative value)
    segment_without_shot,    // index: the segment; from_deg: where it starts
    slopes_not_determined,   // the shots leave the fit rank deficient
    search_not_valid,        // the breakpoint search's gap or shot count is not positive
    breakpoint_is_last,      // index: the last breakpoint cannot be freed
    breakpoint_missing,      // index: no such breakpoint
    segment_crowded,         // index: the free breakpoint; segment, count, expected,
                             // from_deg, to_deg (infinite for the last segment)
    breakpoint_without_room  // index: the free breakpoint; gap_deg: the least gap
  };
  Kind kind = Kind::too_few_breakpoints;
  std::size_t index = 0;
  std::size_t segment = 0;
  std::size_t count = 0;
  std::size_t expected = 0;
  double from_deg = 0.0;
  double to_deg = 0.0;
  double gap_deg = 0.0;
};
// "too_few_breakpoints", ... as the enumerator is spelled, for logs and tests.
const char* name(CompensationProblem::Kind kind);

class ElevationCompensation {
 public:
  // Breakpoints strictly increasing and finite, one slope fewer than
  // breakpoints, all finite. The error says what is wrong.
  static Expected<ElevationCompensation, CompensationProblem> create(
      std::vector<double> breakpoints_deg, std::vector<double> slopes);
  // The paper's defaults: breakpoints 35, 50, 55, 60, 65 degrees.
  static std::vector<double> default_breakpoints_deg();

  // Delta-theta for a line-of-sight elevation theta2 (eq 8), continuous form.
  double compensation_deg(double line_of_sight_theta2_deg) const;
  // Eq 9 exactly as printed (discontinuous at each breakpoint, zero past
  // the last one); kept to document the difference.
  double printed_form_deg(double line_of_sight_theta2_deg) const;

  const std::vector<double>& breakpoints_deg() const { return breakpoints_deg_; }
  const std::vector<double>& slopes() const { return slopes_; }

 private:
  ElevationCompensation(std::vector<double> breakpoints_deg, std::vector<double> slopes);

  std::vector<double> breakpoints_deg_;
  std::vector<double> slopes_;
};

// A test shot: the joint-2 elevation commanded (geometric, degrees from the
// downward vertical) and how far from the robot the water landed.
struct CompensationShot {
  double command_theta2_deg = 0.0;
  double landing_range_m = 0.0;
};

struct CompensationFit {
  std::vector<double> slopes;
  // Per shot: fitted minus observed compensation, in degrees.
  std::vector<double> residuals_deg;
  double rms_residual_deg = 0.0;
};

// Least-squares fit of the slopes k1..kn at fixed breakpoints to test shots
// from a pivot at height_m. Each shot says that a fire seen at
// atan(range / H) needed (command - atan(range / H)) of compensation.
// Fails, naming the problem, where a segment has no shot to determine it.
Expected<CompensationFit, CompensationProblem> fit_compensation_slopes(
    std::span<const CompensationShot> shots, double height_m,
    std::span<const double> breakpoints_deg);

}  // namespace firetrack::geometry
