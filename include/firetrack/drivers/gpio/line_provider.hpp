#pragma once
// The seam between the GPIO logic and the kernel: opening a line by chip and
// name or offset, reading and driving its electrical level, and reading its
// edge events. The libgpiod implementation is libgpiod_line_provider.hpp;
// the tests use a fake, so every rule above this seam is tested without a
// GPIO chip. Nothing here throws: every failure comes back as a message that
// names the chip and the line.

#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "firetrack/common/expected.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers {

struct LineAddress {
  // "gpiochip0", "/dev/gpiochip0", the chip's label or its number: libgpiod
  // looks it up in that order of kinds.
  std::string chip;
  // The line's name (as gpioinfo lists it) or its offset on the chip.
  std::variant<std::string, unsigned int> line;

  bool operator==(const LineAddress&) const = default;
};

// "gpiochip0 line 'VALVE'" or "gpiochip0 line 22", for messages.
std::string describe(const LineAddress& address);

// The chip's internal bias on an input; as_is leaves what the board set.
enum class LineBias { as_is, disabled, pull_up, pull_down };

enum class LineEdge { rising, falling };

template <typename T>
using LineResult = Expected<T, std::string>;

class InputLine {
 public:
  virtual ~InputLine() = default;
  // The electrical level, or why it could not be read.
  virtual LineResult<bool> read_level() = 0;
};

// An input requested with events on both edges, so that a change is seen
// even where the level is back by the time it is read.
class EventLine : public InputLine {
 public:
  // Whether an edge is waiting, waiting at most `timeout` (zero: only looks).
  virtual LineResult<bool> wait_for_edge(hal::Duration timeout) = 0;
  // The oldest waiting edge; call after wait_for_edge reported one.
  virtual LineResult<LineEdge> read_edge() = 0;
};

class OutputLine {
 public:
  virtual ~OutputLine() = default;
  // Drives the level; the reason where that failed.
  virtual std::optional<std::string> write_level(bool high) = 0;
};

// Requests lines for firetrack's exclusive use, active-high: levels are
// electrical, the driver never inverts (hal/digital_io.hpp).
class LineProvider {
 public:
  virtual ~LineProvider() = default;
  virtual LineResult<std::unique_ptr<InputLine>> open_input(const LineAddress& address,
                                                            LineBias bias) = 0;
  virtual LineResult<std::unique_ptr<EventLine>> open_edge_input(const LineAddress& address,
                                                                 LineBias bias) = 0;
  // The line is driven to `initial_high` by the request itself, so that it
  // never shows another level in between.
  virtual LineResult<std::unique_ptr<OutputLine>> open_output(const LineAddress& address,
                                                              bool initial_high) = 0;
};

}  // namespace firetrack::drivers
