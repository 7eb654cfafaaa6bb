#include "firetrack/app/calibration/compensation_messages.hpp"

#include <cmath>
#include <sstream>

namespace firetrack::app {

std::string describe(const geometry::CompensationProblem& problem) {
  using Kind = geometry::CompensationProblem::Kind;
  const std::size_t number = problem.index + 1;
  std::ostringstream text;
  switch (problem.kind) {
    case Kind::too_few_breakpoints:
      text << "needs at least two breakpoints";
      break;
    case Kind::breakpoint_not_finite:
      text << "breakpoint " << number << " is not finite";
      break;
    case Kind::breakpoints_not_increasing:
      text << "breakpoints must increase strictly (breakpoint " << number << ")";
      break;
    case Kind::slope_count_wrong:
      text << "needs one slope fewer than breakpoints (" << problem.expected + 1 << " breakpoints, "
           << problem.count << " slopes)";
      break;
    case Kind::slope_not_finite:
      text << "slope k" << number << " is not finite";
      break;
    case Kind::height_not_positive:
      text << "height must be positive";
      break;
    case Kind::no_shots:
      text << "no shots to fit";
      break;
    case Kind::shot_not_valid:
      text << "shot " << number << " has a non-finite or negative value";
      break;
    case Kind::segment_without_shot:
      text << "no shot lands with a line of sight beyond " << problem.from_deg << " deg, so slope k"
           << problem.segment + 1 << " cannot be determined";
      break;
    case Kind::slopes_not_determined:
      text << "the shots do not determine every slope (rank deficient)";
      break;
    case Kind::search_not_valid:
      text << "the breakpoint search needs a positive gap and shot count";
      break;
    case Kind::breakpoint_is_last:
      text << "breakpoint " << number
           << " is the last: the last slope runs on past it, so no shot can place it";
      break;
    case Kind::breakpoint_missing:
      text << "breakpoint " << number << " does not exist";
      break;
    case Kind::segment_crowded:
      text << "segment " << problem.segment + 1 << " (" << problem.from_deg << " deg ";
      if (std::isfinite(problem.to_deg)) {
        text << "to " << problem.to_deg << " deg";
      } else {
        text << "and beyond";
      }
      text << ") beside free breakpoint " << number << " holds the line of sight of "
           << problem.count << (problem.count == 1 ? " shot" : " shots") << ", fewer than "
           << problem.expected << " at the starting breakpoints: start it elsewhere";
      break;
    case Kind::breakpoint_without_room:
      text << "breakpoint " << number << " has no room to move between its neighbours ("
           << problem.gap_deg << " deg from each)";
      break;
  }
  return text.str();
}

}  // namespace firetrack::app
