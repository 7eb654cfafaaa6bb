#include "firetrack/drivers/modbus/modbus_section.hpp"

#include "firetrack/config/read_keys.hpp"

namespace firetrack::drivers {

namespace {

// Every key of both transports is read (and checked), so that a key of the
// other transport is named as misplaced rather than as unknown.
void check_transport_keys(config::TableReader& table, const ModbusBusConfig& bus) {
  const bool rtu = bus.transport == ModbusTransport::rtu;
  const std::initializer_list<const char*> rtu_only = {"device",    "baud",      "parity",
                                                       "data_bits", "stop_bits", "rs485_mode"};
  const std::initializer_list<const char*> tcp_only = {"host", "port"};
  for (const char* key : rtu ? tcp_only : rtu_only) {
    if (table.has(key)) {
      table.report(key,
                   std::string("applies only to transport = \"") + (rtu ? "tcp" : "rtu") + "\"");
    }
  }
  const char* needed = rtu ? "device" : "host";
  if (!table.has(needed)) table.report(needed, "required key is missing");
}

}  // namespace

ModbusBusConfig read_modbus_bus_section(config::TableReader& table) {
  ModbusBusConfig bus;
  config::read_section(table, modbus_bus_tables(), bus);
  check_transport_keys(table, bus);
  config::report_problems(table, validate_keys(bus));
  return bus;
}

ModbusAxisConfig read_modbus_axis_section(config::TableReader& table) {
  ModbusAxisConfig axis;
  if (!table.path().empty()) axis.name = table.path();
  config::read_section(table, modbus_axis_tables(), axis);
  config::report_problems(table, validate_keys(axis));
  return axis;
}

}  // namespace firetrack::drivers
