#include "firetrack/drivers/gpio/gpio_section.hpp"

#include "firetrack/config/read_keys.hpp"

namespace firetrack::drivers {

namespace {

using config::TableReader;

// How the line's address is written: its chip here or the table's default,
// and either line_name or line_offset.
void check_address(TableReader& table, const std::string& default_chip, const std::string& parent,
                   GpioLine& line) {
  const bool has_chip = table.has("chip");
  if (!has_chip) line.address.chip = default_chip;
  if (line.address.chip.empty()) {
    table.report("chip", has_chip ? "must not be empty"
                                  : "required key is missing (give it here, or once as chip in [" +
                                        parent + "])");
  }
  const bool has_name = table.has("line_name");
  const bool has_offset = table.has("line_offset");
  if (has_name && has_offset) {
    table.report("line_offset",
                 "give the line either by name (line_name) or by offset (line_offset), not both");
  } else if (has_name) {
    const auto* name = std::get_if<std::string>(&line.address.line);
    if (name != nullptr && name->empty()) table.report("line_name", "must not be empty");
  } else if (!has_offset) {
    table.report("",
                 "needs line_name (the line's name, as gpioinfo lists it) or line_offset (its "
                 "number on the chip)");
  }
}

std::optional<GpioLine> read_line(TableReader& gpio, const GpioRole& role,
                                  const std::string& default_chip) {
  std::optional<TableReader> table =
      role.required() ? gpio.required_table(role.key) : gpio.optional_table(role.key);
  if (!table) return std::nullopt;
  GpioLine line;
  config::read_section(*table, config::Tables<GpioLine>{{"", "", gpio_line_keys(role.kind)}}, line);
  check_address(*table, default_chip, gpio.path(), line);
  // The driver starts the motor off whatever a configuration built in code
  // says; a file that says otherwise is wrong.
  if (role.kind == GpioLineKind::motor_enable && line.initial_high) {
    table->report("initial", "must be \"low\": the filter motor is off until a move");
  }
  return line;
}

}  // namespace

GpioConfig read_gpio_section(TableReader& table) {
  GpioConfig config;
  const std::string default_chip = table.string_or("chip", "");
  if (table.has("chip") && default_chip.empty()) table.report("chip", "must not be empty");

  for (const GpioRole& role : gpio_roles()) {
    std::optional<GpioLine> line = read_line(table, role, default_chip);
    if (role.required()) {
      config.*role.line = line.value_or(GpioLine{});
    } else {
      config.*role.optional_line = line;
    }
  }
  if (std::optional<TableReader> filter = table.optional_table("filter")) {
    config.filter.emplace();
    config::read_section(*filter, config::Tables<FilterSettings>{{"", "", gpio_filter_keys()}},
                         *config.filter);
  }
  config::report_problems(table, gpio_rule_problems(config));
  table.reject_unknown_keys();
  return config;
}

}  // namespace firetrack::drivers
