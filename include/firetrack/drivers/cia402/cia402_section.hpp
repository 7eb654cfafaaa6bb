#pragma once
// The reader of one CiA 402 axis's table ([devices.cia402.azimuth] or
// [devices.cia402.elevation]).

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/cia402/cia402_config.hpp"

namespace firetrack::drivers {

// Reads every key of `table` (reporting unknown ones, so read any key of
// your own from the same reader first) and the rules of validate_keys().
Cia402AxisConfig read_cia402_axis_section(config::TableReader& table);

}  // namespace firetrack::drivers
