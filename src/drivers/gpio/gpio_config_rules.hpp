#pragma once
// The configuration rules that span several keys, in one place for the
// reader (which reports them at the key, with its line) and for validate().

#include <string>
#include <string_view>
#include <vector>

#include "firetrack/drivers/gpio/gpio_config.hpp"

namespace firetrack::drivers {

struct RoleLine {
  std::string_view role;  // the key of its table in [devices.gpio]
  const GpioLine* line;
};

// Every configured line with its role, in the order of the documentation.
std::vector<RoleLine> role_lines(const GpioConfig& config);

struct RuleViolation {
  std::string key;  // a role, or "filter"
  std::string message;
};

std::vector<RuleViolation> cross_key_problems(const GpioConfig& config);

}  // namespace firetrack::drivers
