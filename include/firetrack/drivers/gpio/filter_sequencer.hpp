#pragma once
// The IR filter's move sequence, as a state machine driven by the caller's
// time: GpioFilterSwitch runs it in its own thread, the tests step it with
// a fake clock. Not thread-safe on its own.
//
// A move drives the motor (the select line to the target's level, or the
// direction line and then enable high) until the target's limit switch
// reads reached, or, without limit switches, until travel_s has passed;
// then enable goes low. With limit switches, no confirmation within
// travel_s + margin_s is a fault (FilterStatus::fault, motor off). settled_at
// is when the filter arrived: when the limit switch was first seen reached,
// or the start of the move plus travel_s.

#include <memory>
#include <optional>
#include <string>

#include "firetrack/drivers/gpio/gpio_config.hpp"
#include "firetrack/drivers/gpio/line_provider.hpp"
#include "firetrack/hal/filter_switch.hpp"

namespace firetrack::drivers {

struct FilterLines {
  std::unique_ptr<OutputLine> select;     // FilterDrive::select
  std::unique_ptr<OutputLine> direction;  // FilterDrive::direction_enable
  std::unique_ptr<OutputLine> enable;     // FilterDrive::direction_enable; high = motor on
  std::unique_ptr<InputLine> limit_in;    // both or neither
  std::unique_ptr<InputLine> limit_out;
};

class FilterSequencer {
 public:
  // Switches the motor off and, with limit switches, takes the position
  // they show as the start position (unknown without them).
  FilterSequencer(const FilterSettings& settings, FilterLines lines, hal::Timestamp now);
  ~FilterSequencer();
  FilterSequencer(FilterSequencer&&) noexcept;
  FilterSequencer& operator=(FilterSequencer&&) = delete;

  // Starts a move toward ir_in or visible (other positions are ignored). A
  // request for the move in progress, or for the position the filter is
  // confirmed at without a fault, changes nothing; a request after a fault
  // tries again.
  void request(hal::FilterPosition target, hal::Timestamp now);
  // Samples the limit switches and the time, and ends the move on arrival,
  // timeout or a failed line.
  void step(hal::Timestamp now);
  // Switches the motor off and abandons a move in progress.
  void shut_down();

  bool moving() const { return moving_; }
  const hal::FilterStatus& status() const { return status_; }

 private:
  struct LimitReading {
    bool at_in = false;
    bool at_out = false;
  };
  bool has_limits() const;
  LineResult<LimitReading> read_limits();
  // The start position while its limit switch still reads reached, else moving.
  hal::FilterPosition position_during_move(const LimitReading& limits) const;
  std::string both_limits_message() const;
  std::optional<std::string> drive_toward(hal::FilterPosition target);
  std::optional<std::string> motor_off();
  void arrive(hal::Timestamp at, bool already_there);
  void fail(std::string reason, hal::FilterPosition position, hal::Timestamp now);
  void log_fault(hal::Timestamp now);

  FilterSettings settings_;
  FilterLines lines_;
  hal::FilterStatus status_;
  bool moving_ = false;
  hal::FilterPosition target_ = hal::FilterPosition::unknown;
  hal::Timestamp move_started_;
  std::string last_fault_logged_;
  hal::Timestamp last_fault_logged_at_;
};

// "ir_in", "visible", "moving", "unknown".
const char* to_string(hal::FilterPosition position);

}  // namespace firetrack::drivers
