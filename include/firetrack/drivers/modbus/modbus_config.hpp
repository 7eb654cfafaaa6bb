#pragma once
// Settings of servo axes driven over Modbus: the bus (RTU over RS-485 or
// TCP) and, per drive, its register map, scaling, status bits and command
// words, so that a common servo drive is described in the configuration
// file rather than in code. docs/hardware-modbus.md lists every key.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/config/config_keys.hpp"

namespace firetrack::drivers {

enum class ModbusTransport { rtu, tcp };
enum class SerialParity { none, even, odd };

struct ModbusBusConfig {
  ModbusTransport transport = ModbusTransport::rtu;

  // RTU over RS-485.
  std::string device;  // the serial port, e.g. /dev/ttyUSB0
  int baud = 19200;
  SerialParity parity = SerialParity::even;  // 8E1 is the Modbus default
  int data_bits = 8;
  int stop_bits = 1;
  // Ask the kernel to drive the transceiver's direction (TIOCSRS485); a
  // port that refuses is logged and used as it is.
  bool rs485_mode = false;

  // TCP.
  std::string host;
  int port = 502;

  // Both.
  double response_timeout_s = 0.1;  // for one whole answer
  int retries = 1;                  // further attempts after a timeout or a damaged answer
  double poll_period_s = 0.02;      // status and position of every axis, once per period
  // An axis is communication_lost after this many failed polls in a row, or
  // when no good answer came for lost_after_s, whichever comes first.
  int lost_after_failed_polls = 3;
  double lost_after_s = 0.5;
  // Reopening the port or connection, and asking a lost drive again: the
  // wait doubles from min to max while it keeps failing.
  double reconnect_min_s = 0.2;
  double reconnect_max_s = 5.0;
};

enum class RegisterType { holding, input };
enum class WordOrder { high_first, low_first };

struct RegisterRef {
  int address = 0;  // protocol address, 0-based (holding register 40001 is 0)
  RegisterType type = RegisterType::holding;
};

struct ModbusAxisConfig {
  std::string name = "axis";  // for messages; the reader uses the table's path
  int unit_id = 1;

  // The register map. Written values are always holding registers.
  int control_word_register = 0;
  RegisterRef status_word;
  int target_position_register = 0;  // signed 32-bit, two registers
  RegisterRef actual_position;       // signed 32-bit, two registers
  int speed_register = 0;            // unsigned, speed_words registers
  int speed_words = 1;
  std::optional<RegisterRef> fault_code;         // read when the fault bit is set
  WordOrder word_order = WordOrder::high_first;  // of every 32-bit value

  // Scaling, and the limits the driver applies before it writes.
  double counts_per_deg = 1.0;
  double speed_units_per_dps = 1.0;
  double max_speed_dps = 60.0;
  double travel_min_deg = -180.0;  // move targets are clamped to the travel
  double travel_max_deg = 180.0;
  // settled also needs the position this close to the target, so that an
  // in-position bit left over from the previous move does not count.
  double in_position_tolerance_deg = 0.5;

  // Status word bit numbers (0 to 15).
  int enabled_bit = 0;
  int in_position_bit = 1;
  int fault_bit = 2;
  std::optional<int> moving_bit;
  std::optional<int> limit_bit;  // set: hal::AxisFault::limit_reached

  // Control word values written for each command, in order (a rising edge
  // is a low value followed by a high one). start_move follows the writes
  // of target and speed.
  std::vector<std::uint16_t> enable_sequence;
  std::vector<std::uint16_t> disable_sequence;
  std::vector<std::uint16_t> start_move_sequence;
  std::vector<std::uint16_t> halt_sequence;
  std::vector<std::uint16_t> fault_reset_sequence;
  double sequence_step_delay_s = 0.0;  // between the values of one sequence

  // One-register values go out with function 6 (write single register);
  // false: function 16 for everything, for drives that know only that.
  bool use_write_single_register = true;
};

// The bus table's keys and an axis table's, each with its range, unit and
// doc; the defaults are the initialisers above.
const config::Tables<ModbusBusConfig>& modbus_bus_tables();
const config::Tables<ModbusAxisConfig>& modbus_axis_tables();

// Every problem: values outside their keys' ranges (for settings built in
// code), then the rules across keys, each at its key. Empty when the
// settings hold.
std::vector<config::KeyProblem> validate_keys(const ModbusBusConfig& bus);
std::vector<config::KeyProblem> validate_keys(const ModbusAxisConfig& axis);
// The axes sharing one bus: distinct unit ids, in the transport's range;
// each key names its axis ("elevation.unit_id").
std::vector<config::KeyProblem> validate_keys(const ModbusBusConfig& bus,
                                              const std::vector<ModbusAxisConfig>& axes);
// The same as "key: problem" lines.
std::vector<std::string> validate(const ModbusBusConfig& bus);
std::vector<std::string> validate(const ModbusAxisConfig& axis);
std::vector<std::string> validate(const ModbusBusConfig& bus,
                                  const std::vector<ModbusAxisConfig>& axes);

}  // namespace firetrack::drivers
