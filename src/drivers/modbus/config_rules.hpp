#pragma once
// The rules a Modbus configuration must hold beyond each key's own range,
// as problems naming the key they are reported at, so that the TOML reader
// can point at its line and validate() can spell them out.

#include <string>
#include <vector>

#include "firetrack/drivers/modbus/modbus_config.hpp"

namespace firetrack::drivers::modbus_detail {

struct ConfigProblem {
  std::string key;
  std::string message;
};

std::vector<ConfigProblem> bus_problems(const ModbusBusConfig& bus);
std::vector<ConfigProblem> axis_problems(const ModbusAxisConfig& axis);
std::vector<ConfigProblem> shared_bus_problems(const ModbusBusConfig& bus,
                                               const std::vector<ModbusAxisConfig>& axes);

}  // namespace firetrack::drivers::modbus_detail
