#pragma once
// Which GPIO line does what: one entry per role (the inputs and outputs of
// hal::Devices and the IR filter's drive and limit switches), and how the
// filter is driven. Read from the [devices.gpio] table; the keys are
// documented in docs/hardware-gpio.md.

#include <optional>
#include <string>
#include <vector>

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/gpio/line_provider.hpp"

namespace firetrack::drivers {

struct GpioLine {
  LineAddress address;
  LineBias bias = LineBias::as_is;  // inputs only
  // Outputs only: the level the line is requested with, and driven back to
  // when the driver is shut down: the safe level.
  bool initial_high = false;
};

enum class FilterDrive {
  select,            // one line: its level chooses the end position
  direction_enable,  // a motor: direction line plus enable (high = motor on)
};

struct FilterSettings {
  FilterDrive drive = FilterDrive::select;
  // select: the level of the select line that puts the IR filter in;
  // direction_enable: the direction level that moves it in.
  bool in_level_high = true;
  // The level a limit switch reads once its end position is reached.
  bool limit_active_high = true;
  // How long a move takes. Without limit switches the move counts as done
  // after it; with them, no confirmation within travel_s + margin_s is a fault.
  double travel_s = 0.5;
  double margin_s = 0.25;
  // How often the filter's thread samples the limit switches during a move.
  double poll_interval_s = 0.002;
};

struct GpioConfig {
  GpioLine fire_alarm;  // requested with events on both edges: a pulse is not lost
  GpioLine estop;
  GpioLine water_flow;
  GpioLine valve;
  GpioLine pump;
  GpioLine relay_fire_confirmed;
  GpioLine relay_spraying;
  GpioLine relay_fault;
  // No [filter] table: the filter is not on GPIO (no FilterSwitch is built).
  std::optional<FilterSettings> filter;
  std::optional<GpioLine> filter_select;     // drive select
  std::optional<GpioLine> filter_direction;  // drive direction_enable
  std::optional<GpioLine> filter_enable;     // drive direction_enable
  // Both or neither.
  std::optional<GpioLine> filter_limit_in;
  std::optional<GpioLine> filter_limit_out;
};

// Reads the [devices.gpio] table (passed as `table`), records every problem
// with its file, line and key, and rejects unknown keys in it and below it.
GpioConfig read_gpio_config(config::TableReader& table);

// The rules that span several keys (a line used by two roles, limit switches
// for one end only, the filter drive's lines), and empty chips or names, for
// a configuration built in code. Empty when it is sound.
std::vector<std::string> validate(const GpioConfig& config);

}  // namespace firetrack::drivers
