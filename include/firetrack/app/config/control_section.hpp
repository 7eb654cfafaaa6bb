#pragma once
// The [control] section of the configuration: input wiring, output
// polarity, the scan, locate, compensate, spray-track, soak and fault
// timings. All optional; every key defaults to ControlConfig's value. The
// keys are control::control_tables(); the rules across keys
// (control::validate_keys) are checked once the vision section is read too,
// by load_config.

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/control/control_config.hpp"

namespace firetrack::app {

control::ControlConfig read_control_section(config::TableReader& table);

}  // namespace firetrack::app
