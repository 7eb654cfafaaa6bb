#pragma once
// The IR narrow-band filter (4.2 to 4.5 um) in front of the sensor: in for
// flames, out for the water jet in natural light.

#include <optional>
#include <string>

#include "firetrack/hal/clock.hpp"

namespace firetrack::hal {

enum class FilterPosition {
  ir_in,    // the narrow-band filter covers the sensor
  visible,  // the filter is out of the light path
  moving,   // between the end positions
  unknown,  // no end position confirmed (at start, or after a fault)
};

struct FilterStatus {
  FilterPosition position = FilterPosition::unknown;
  // The position asked for last.
  FilterPosition requested = FilterPosition::unknown;
  // When the filter last arrived at an end position; frames captured
  // before this (plus a settle time) were exposed through a moving filter.
  Timestamp settled_at;
  // The mechanism reported a failure (limit switch never reached, motor
  // driver fault). Cleared by the next successful move.
  std::optional<std::string> fault;
};

class FilterSwitch {
 public:
  virtual ~FilterSwitch() = default;
  // Starts a move toward `position` (ir_in or visible) and returns at once.
  virtual void request(FilterPosition position) = 0;
  virtual FilterStatus status() const = 0;
};

}  // namespace firetrack::hal
