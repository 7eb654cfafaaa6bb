#pragma once
// The [control] section of the configuration: input wiring, output
// polarity, the scan, locate, compensate, spray-track, soak and fault
// timings. All optional; every key defaults to ControlConfig's value. The
// rules across keys (control::validate) are checked once the vision
// section is read too, by load_config.

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/control/control_config.hpp"
#include "firetrack/geometry/aim_solver.hpp"

namespace firetrack::app {

// `limits`: the joints' limits from [robot], which test-shot aims must keep.
void read_control(config::TableReader& table, control::ControlConfig& control,
                  const geometry::AimLimits& limits);

}  // namespace firetrack::app
