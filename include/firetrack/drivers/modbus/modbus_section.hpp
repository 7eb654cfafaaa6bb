#pragma once
// The readers of the Modbus tables: the bus ([devices.modbus]) and each
// axis ([devices.modbus.azimuth], [devices.modbus.elevation]).

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/modbus/modbus_config.hpp"

namespace firetrack::drivers {

// Each reads one table, records every problem (file, line, key) in the
// reader's document, including the rules of validate_keys(), and reports
// the table's unknown keys: a caller reads its own keys first.
ModbusBusConfig read_modbus_bus_section(config::TableReader& table);
ModbusAxisConfig read_modbus_axis_section(config::TableReader& table);

}  // namespace firetrack::drivers
