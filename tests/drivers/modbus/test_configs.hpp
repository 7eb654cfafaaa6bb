#pragma once
// The settings the driver's tests run with: register maps that the
// simulated drive (drive_simulator.hpp) implements, and bus timings short
// enough for tests while generous enough for a busy machine.

#include <string>

#include "firetrack/drivers/modbus/modbus_config.hpp"

namespace firetrack::drivers::testing {

// Read-only values in adjacent input registers (one read per poll), target
// and speed adjacent (one write), 16-bit speed, function 6 for one word.
ModbusAxisConfig compact_axis(int unit_id, WordOrder order);
// Everything in holding registers apart from each other, 32-bit speed,
// function 16 only: every value its own request.
ModbusAxisConfig spread_axis(int unit_id, WordOrder order);

ModbusBusConfig tcp_bus(int port);
ModbusBusConfig rtu_bus(const std::string& device);

}  // namespace firetrack::drivers::testing
