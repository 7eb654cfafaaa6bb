#include <cmath>
#include <set>

#include "config_rules.hpp"
#include "firetrack/drivers/modbus/modbus_config.hpp"

namespace firetrack::drivers {
namespace {

using config::NumberRange;
using config::TableReader;

// Reads keys of one table and remembers which ones already have a problem,
// so that the cross-key rules run afterwards do not report them twice.
class KeyReader {
 public:
  explicit KeyReader(TableReader& table) : table_(table) {}

  bool present(const char* key) const { return table_.has(key); }

  int integer(const char* key, int fallback, int min, int max) {
    return static_cast<int>(table_.integer_or(key, fallback, min, max));
  }
  int required_integer(const char* key, int fallback, int min, int max) {
    if (!require(key)) return fallback;
    return integer(key, fallback, min, max);
  }
  double number(const char* key, double fallback, const NumberRange& range) {
    return table_.number_or(key, fallback, range);
  }
  double required_number(const char* key, double fallback, const NumberRange& range) {
    if (!require(key)) return fallback;
    return number(key, fallback, range);
  }
  std::string required_string(const char* key) {
    if (!require(key)) return {};
    std::string value = table_.string_or(key, {});
    if (value.empty() && table_.has(key)) complain(key, "must not be empty");
    return value;
  }
  std::string choice(const char* key, std::string fallback,
                     const std::vector<std::string>& allowed) {
    return table_.choice_or(key, std::move(fallback), allowed);
  }
  bool boolean(const char* key, bool fallback) { return table_.boolean_or(key, fallback); }

  // Control word values: whole numbers from 0 to 65535, at least one.
  std::vector<std::uint16_t> required_words(const char* key) {
    std::vector<std::uint16_t> words;
    if (!require(key)) return words;
    const std::size_t issues_before = reported_.size();
    const std::vector<double> values =
        table_.numbers_or(key, {}, 0, NumberRange::between(0.0, 65535.0));
    if (values.empty()) {
      reported_.insert(key);  // the reader has said why
      return words;
    }
    for (std::size_t index = 0; index < values.size(); ++index) {
      if (values[index] != std::floor(values[index])) {
        complain(key, "element " + std::to_string(index + 1) + " must be a whole number (got " +
                          std::to_string(values[index]) + ")");
      }
    }
    if (reported_.size() != issues_before) return {};
    for (const double value : values) words.push_back(static_cast<std::uint16_t>(value));
    return words;
  }

  std::string string(const char* key) { return table_.string_or(key, {}); }

  // A key that applies only to the other transport (it is still read, so
  // that it is not also called unknown).
  void misplaced(const char* key, const char* transport) {
    if (!table_.has(key)) return;
    complain(key, std::string("applies only to transport = \"") + transport + "\"");
  }

  void report_rules(const std::vector<modbus_detail::ConfigProblem>& problems) {
    for (const auto& problem : problems) {
      if (!reported_.contains(problem.key)) table_.report(problem.key, problem.message);
    }
  }

 private:
  bool require(const char* key) {
    if (table_.has(key)) return true;
    complain(key, "required key is missing");
    return false;
  }
  void complain(const char* key, std::string message) {
    reported_.insert(key);
    table_.report(key, std::move(message));
  }

  TableReader& table_;
  std::set<std::string, std::less<>> reported_;
};

RegisterType register_type(KeyReader& keys, const char* key) {
  return keys.choice(key, "holding", {"holding", "input"}) == "input" ? RegisterType::input
                                                                      : RegisterType::holding;
}

std::optional<int> optional_bit(KeyReader& keys, const char* key) {
  if (!keys.present(key)) return std::nullopt;
  const int bit = keys.integer(key, -1, 0, 15);
  if (bit < 0) return std::nullopt;
  return bit;
}

// Every key of both transports is read (and checked), so that a key of the
// other transport is named as misplaced rather than as unknown.
void read_transport(KeyReader& keys, ModbusBusConfig& bus) {
  const bool rtu = bus.transport == ModbusTransport::rtu;
  if (rtu) {
    for (const char* key : {"host", "port"}) keys.misplaced(key, "tcp");
    bus.device = keys.required_string("device");
    (void)keys.string("host");
  } else {
    for (const char* key : {"device", "baud", "parity", "data_bits", "stop_bits", "rs485_mode"}) {
      keys.misplaced(key, "rtu");
    }
    bus.host = keys.required_string("host");
    (void)keys.string("device");
  }
  bus.baud = keys.integer("baud", bus.baud, 1, 4000000);
  const std::string parity = keys.choice("parity", "even", {"none", "even", "odd"});
  bus.parity = parity == "none"  ? SerialParity::none
               : parity == "odd" ? SerialParity::odd
                                 : SerialParity::even;
  bus.data_bits = keys.integer("data_bits", bus.data_bits, 5, 8);
  bus.stop_bits = keys.integer("stop_bits", bus.stop_bits, 1, 2);
  bus.rs485_mode = keys.boolean("rs485_mode", bus.rs485_mode);
  bus.port = keys.integer("port", bus.port, 1, 65535);
}

void read_register_map(KeyReader& keys, ModbusAxisConfig& axis) {
  axis.control_word_register = keys.required_integer("control_word_register", 0, 0, 65535);
  axis.status_word.address = keys.required_integer("status_word_register", 0, 0, 65535);
  axis.status_word.type = register_type(keys, "status_word_register_type");
  axis.target_position_register = keys.required_integer("target_position_register", 0, 0, 65534);
  axis.actual_position.address = keys.required_integer("actual_position_register", 0, 0, 65534);
  axis.actual_position.type = register_type(keys, "actual_position_register_type");
  axis.speed_words = keys.integer("speed_words", axis.speed_words, 1, 2);
  axis.speed_register = keys.required_integer("speed_register", 0, 0, 65535);
  if (keys.present("fault_code_register")) {
    axis.fault_code = RegisterRef{keys.integer("fault_code_register", 0, 0, 65535),
                                  register_type(keys, "fault_code_register_type")};
  } else if (keys.present("fault_code_register_type")) {
    register_type(keys, "fault_code_register_type");
  }
  axis.word_order =
      keys.choice("word_order", "high_first", {"high_first", "low_first"}) == "low_first"
          ? WordOrder::low_first
          : WordOrder::high_first;
}

void read_scaling(KeyReader& keys, ModbusAxisConfig& axis) {
  const NumberRange scale = NumberRange::positive(1e9);
  axis.counts_per_deg = keys.required_number("counts_per_deg", 1.0, scale);
  axis.speed_units_per_dps = keys.required_number("speed_units_per_dps", 1.0, scale);
  axis.max_speed_dps =
      keys.number("max_speed_dps", axis.max_speed_dps, NumberRange::positive(3600.0));
  const NumberRange travel = NumberRange::between(-36000.0, 36000.0);
  axis.travel_min_deg = keys.number("travel_min_deg", axis.travel_min_deg, travel);
  axis.travel_max_deg = keys.number("travel_max_deg", axis.travel_max_deg, travel);
  axis.in_position_tolerance_deg = keys.number(
      "in_position_tolerance_deg", axis.in_position_tolerance_deg, NumberRange::positive(360.0));
}

void read_bits_and_commands(KeyReader& keys, ModbusAxisConfig& axis) {
  axis.enabled_bit = keys.required_integer("enabled_bit", axis.enabled_bit, 0, 15);
  axis.in_position_bit = keys.required_integer("in_position_bit", axis.in_position_bit, 0, 15);
  axis.fault_bit = keys.required_integer("fault_bit", axis.fault_bit, 0, 15);
  axis.moving_bit = optional_bit(keys, "moving_bit");
  axis.limit_bit = optional_bit(keys, "limit_bit");
  axis.enable_sequence = keys.required_words("enable_sequence");
  axis.disable_sequence = keys.required_words("disable_sequence");
  axis.start_move_sequence = keys.required_words("start_move_sequence");
  axis.halt_sequence = keys.required_words("halt_sequence");
  axis.fault_reset_sequence = keys.required_words("fault_reset_sequence");
  axis.sequence_step_delay_s = keys.number("sequence_step_delay_s", axis.sequence_step_delay_s,
                                           NumberRange::between(0.0, 1.0));
  axis.use_write_single_register =
      keys.boolean("use_write_single_register", axis.use_write_single_register);
}

}  // namespace

ModbusBusConfig read_modbus_bus_config(TableReader& table) {
  ModbusBusConfig bus;
  KeyReader keys(table);
  if (!table.has("transport")) table.report("transport", "required key is missing");
  const std::string transport = keys.choice("transport", "rtu", {"rtu", "tcp"});
  bus.transport = transport == "tcp" ? ModbusTransport::tcp : ModbusTransport::rtu;
  read_transport(keys, bus);
  const NumberRange seconds = NumberRange::positive(600.0);
  bus.response_timeout_s =
      keys.number("response_timeout_s", bus.response_timeout_s, NumberRange::positive(10.0));
  bus.retries = keys.integer("retries", bus.retries, 0, 10);
  bus.poll_period_s = keys.number("poll_period_s", bus.poll_period_s, NumberRange::positive(10.0));
  bus.lost_after_failed_polls =
      keys.integer("lost_after_failed_polls", bus.lost_after_failed_polls, 1, 1000);
  bus.lost_after_s = keys.number("lost_after_s", bus.lost_after_s, seconds);
  bus.reconnect_min_s = keys.number("reconnect_min_s", bus.reconnect_min_s, seconds);
  bus.reconnect_max_s = keys.number("reconnect_max_s", bus.reconnect_max_s, seconds);
  keys.report_rules(modbus_detail::bus_problems(bus));
  table.reject_unknown_keys();
  return bus;
}

ModbusAxisConfig read_modbus_axis_config(TableReader& table) {
  ModbusAxisConfig axis;
  if (!table.path().empty()) axis.name = table.path();
  KeyReader keys(table);
  axis.unit_id = keys.required_integer("unit_id", axis.unit_id, 0, 255);
  read_register_map(keys, axis);
  read_scaling(keys, axis);
  read_bits_and_commands(keys, axis);
  keys.report_rules(modbus_detail::axis_problems(axis));
  table.reject_unknown_keys();
  return axis;
}

}  // namespace firetrack::drivers
