#pragma once
// The values a number may take, inclusive bounds unless said otherwise: the
// range a configuration key is read against and documented with.

#include <sstream>
#include <string>

namespace firetrack::config {

struct NumberRange {
  double min;
  double max;
  bool min_exclusive = false;
  bool max_exclusive = false;

  static NumberRange positive(double max) { return {0.0, max, true, false}; }
  static NumberRange between(double min, double max) { return {min, max}; }

  bool contains(double value) const {
    const bool above_min = min_exclusive ? value > min : value >= min;
    const bool below_max = max_exclusive ? value < max : value <= max;
    return above_min && below_max;
  }
  // "at least 0 and at most 10", "greater than 0 and at most 5".
  std::string describe() const {
    return std::string(min_exclusive ? "greater than " : "at least ") + format(min) +
           (max_exclusive ? " and less than " : " and at most ") + format(max);
  }
  // As a number is written in messages and documentation: 12 significant
  // digits, no trailing zeros.
  static std::string format(double value) {
    std::ostringstream text;
    text.precision(12);
    text << value;
    return text.str();
  }
};

}  // namespace firetrack::config
