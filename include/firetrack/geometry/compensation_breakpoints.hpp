#pragma once
// Fitting eq 9's breakpoints as well as its slopes, where commissioning asks
// for it: test shots over a range of elevations show where the jet's
// compensation changes slope on this site, which need not be the paper's
// 35, 50, 55 and 60 degrees.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "firetrack/common/expected.hpp"
#include "firetrack/geometry/compensation.hpp"

namespace firetrack::geometry {

struct BreakpointSearch {
  // 0-based indices into the starting breakpoints of those to move. The
  // last breakpoint is not among them: the continuous form's last slope
  // runs on past it, so nothing the shots show depends on it.
  std::vector<std::size_t> free_indices;
  // Free breakpoints keep at least this far from their neighbours.
  double min_gap_deg = 2.0;
  // Every segment beside a free breakpoint keeps at least this many shots'
  // lines of sight inside it, so no slope is fitted to a single shot.
  int min_shots_per_segment = 2;
};

struct CompensationBreakpointFit {
  std::vector<double> breakpoints_deg;  // the starting ones with the free ones moved
  CompensationFit fit;                  // slopes and residuals at those breakpoints
  double start_rms_residual_deg = 0.0;  // the slopes' fit at the starting breakpoints
};

// Least squares over the slopes and the free breakpoints together. The
// residual is piecewise smooth in a breakpoint (its pieces end where a
// shot's line of sight is crossed), so each free breakpoint in turn is
// placed by a scan of its allowed interval in 0.25 degree steps and a
// golden-section refinement about the best step, and the turns repeat until
// no breakpoint moves; with none free, it is the slopes' fit alone. Fails,
// naming the problem, where the starting breakpoints or a free index leave a
// segment without enough shots.
Expected<CompensationBreakpointFit, CompensationProblem> fit_compensation_breakpoints(
    std::span<const CompensationShot> shots, double height_m,
    std::span<const double> start_breakpoints_deg, const BreakpointSearch& search);

}  // namespace firetrack::geometry
