#pragma once
// The eq 9 compensation's problems (geometry::CompensationProblem) in
// words, numbered as people count: breakpoint, slope k, segment and shot
// numbers start at 1, as in the configuration and the shots file.

#include <string>

#include "firetrack/geometry/compensation.hpp"

namespace firetrack::app {

std::string describe(const geometry::CompensationProblem& problem);

}  // namespace firetrack::app
