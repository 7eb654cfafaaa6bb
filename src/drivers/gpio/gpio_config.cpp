#include "firetrack/drivers/gpio/gpio_config.hpp"

#include "gpio_config_rules.hpp"

namespace firetrack::drivers {

namespace {

using config::NumberRange;
using config::TableReader;

// Far more than any GPIO chip has lines: catches a pin number of another
// numbering scheme (the legacy global sysfs numbers run into the hundreds).
constexpr long long kMaxLineOffset = 4095;
constexpr double kMaxTravelS = 30.0;
const std::vector<std::string> kLevels{"low", "high"};

enum class LineKind { input, output, motor_enable };

void read_address(TableReader& table, const std::string& default_chip, const std::string& parent,
                  GpioLine& line) {
  const bool has_chip = table.has("chip");
  line.address.chip = table.string_or("chip", default_chip);
  if (line.address.chip.empty()) {
    table.report("chip", has_chip ? "must not be empty"
                                  : "required key is missing (give it here, or once as chip in [" +
                                        parent + "])");
  }
  const bool has_name = table.has("line_name");
  const bool has_offset = table.has("line_offset");
  const std::string name = table.string_or("line_name", "");
  // -1 marks an offset that was given wrong (and has been reported).
  const long long offset = table.integer_or("line_offset", -1, 0, kMaxLineOffset);
  if (has_name && has_offset) {
    table.report("line_offset",
                 "give the line either by name (line_name) or by offset (line_offset), not both");
  } else if (has_name) {
    if (name.empty()) table.report("line_name", "must not be empty");
    line.address.line = name;
  } else if (has_offset) {
    if (offset >= 0) line.address.line = static_cast<unsigned int>(offset);
  } else {
    table.report("",
                 "needs line_name (the line's name, as gpioinfo lists it) or line_offset (its "
                 "number on the chip)");
  }
}

LineBias to_bias(const std::string& name) {
  if (name == "disabled") return LineBias::disabled;
  if (name == "pull_up") return LineBias::pull_up;
  if (name == "pull_down") return LineBias::pull_down;
  return LineBias::as_is;
}

std::optional<GpioLine> read_line(TableReader& gpio, std::string_view role, LineKind kind,
                                  const std::string& default_chip, bool required) {
  std::optional<TableReader> table =
      required ? gpio.required_table(role) : gpio.optional_table(role);
  if (!table) return std::nullopt;
  GpioLine line;
  read_address(*table, default_chip, gpio.path(), line);
  switch (kind) {
    case LineKind::input:
      line.bias =
          to_bias(table->choice_or("bias", "as_is", {"as_is", "disabled", "pull_up", "pull_down"}));
      break;
    case LineKind::output:
      line.initial_high = table->choice_or("initial", "low", kLevels) == "high";
      break;
    case LineKind::motor_enable:
      if (table->choice_or("initial", "low", kLevels) == "high") {
        table->report("initial", "must be \"low\": the filter motor is off until a move");
      }
      break;
  }
  table->reject_unknown_keys();
  return line;
}

GpioLine read_required_line(TableReader& gpio, std::string_view role, LineKind kind,
                            const std::string& default_chip) {
  return read_line(gpio, role, kind, default_chip, true).value_or(GpioLine{});
}

std::optional<FilterSettings> read_filter(TableReader& gpio) {
  std::optional<TableReader> table = gpio.optional_table("filter");
  if (!table) return std::nullopt;
  FilterSettings filter;
  filter.drive = table->choice_or("mode", "select", {"select", "direction_enable"}) == "select"
                     ? FilterDrive::select
                     : FilterDrive::direction_enable;
  filter.in_level_high = table->choice_or("in_level", "high", kLevels) == "high";
  filter.limit_active_high = table->choice_or("limit_active_level", "high", kLevels) == "high";
  filter.travel_s = table->required_number("travel_s", NumberRange::positive(kMaxTravelS));
  filter.margin_s =
      table->number_or("margin_s", filter.margin_s, NumberRange::between(0.0, kMaxTravelS));
  filter.poll_interval_s = static_cast<double>(table->integer_or("poll_ms", 2, 1, 100)) / 1000.0;
  table->reject_unknown_keys();
  return filter;
}

}  // namespace

GpioConfig read_gpio_config(TableReader& table) {
  GpioConfig config;
  const std::string default_chip = table.string_or("chip", "");
  if (table.has("chip") && default_chip.empty()) table.report("chip", "must not be empty");

  config.fire_alarm = read_required_line(table, "fire_alarm", LineKind::input, default_chip);
  config.estop = read_required_line(table, "estop", LineKind::input, default_chip);
  config.water_flow = read_required_line(table, "water_flow", LineKind::input, default_chip);
  config.valve = read_required_line(table, "valve", LineKind::output, default_chip);
  config.pump = read_required_line(table, "pump", LineKind::output, default_chip);
  config.relay_fire_confirmed =
      read_required_line(table, "relay_fire_confirmed", LineKind::output, default_chip);
  config.relay_spraying =
      read_required_line(table, "relay_spraying", LineKind::output, default_chip);
  config.relay_fault = read_required_line(table, "relay_fault", LineKind::output, default_chip);

  config.filter = read_filter(table);
  config.filter_select = read_line(table, "filter_select", LineKind::output, default_chip, false);
  config.filter_direction =
      read_line(table, "filter_direction", LineKind::output, default_chip, false);
  config.filter_enable =
      read_line(table, "filter_enable", LineKind::motor_enable, default_chip, false);
  config.filter_limit_in =
      read_line(table, "filter_limit_in", LineKind::input, default_chip, false);
  config.filter_limit_out =
      read_line(table, "filter_limit_out", LineKind::input, default_chip, false);

  for (const RuleViolation& problem : cross_key_problems(config)) {
    table.report(problem.key, problem.message);
  }
  table.reject_unknown_keys();
  return config;
}

}  // namespace firetrack::drivers
