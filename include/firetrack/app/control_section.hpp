#pragma once
// The [control] section of the configuration: input wiring, output
// polarity, the scan, locate, compensate, spray-track, soak and fault
// timings. All optional; every key defaults to ControlConfig's value. The
// rules across keys (control::validate) are checked once the vision
// section is read too, by load_config.

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/control/control_config.hpp"

namespace firetrack::app {

void read_control(config::TableReader& table, control::ControlConfig& control);

}  // namespace firetrack::app
