#pragma once
// The reader of the [devices.gpio] table.

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/gpio/gpio_config.hpp"

namespace firetrack::drivers {

// Reads the [devices.gpio] table (passed as `table`), records every problem
// with its file, line and key, and rejects unknown keys in it and below it.
GpioConfig read_gpio_section(config::TableReader& table);

}  // namespace firetrack::drivers
