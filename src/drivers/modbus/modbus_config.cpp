#include "firetrack/drivers/modbus/modbus_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace firetrack::drivers {
namespace {

using config::Keys;
using config::NumberRange;
using ConfigProblem = config::KeyProblem;

// The rates libmodbus maps to termios speeds; any other silently becomes
// 9600 there, so it is refused here.
constexpr std::array<int, 11> kSupportedBauds = {1200,  2400,   4800,   9600,   19200, 38400,
                                                 57600, 115200, 230400, 460800, 921600};

std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

class Problems {
 public:
  void add(std::string key, std::string message) {
    list.push_back({std::move(key), std::move(message)});
  }
  void within(const char* key, long long value, long long min, long long max) {
    if (value < min || value > max) {
      add(key, "must be from " + std::to_string(min) + " to " + std::to_string(max) + " (got " +
                   std::to_string(value) + ")");
    }
  }
  std::vector<ConfigProblem> list;
};

struct Span {
  const char* key;
  int first;
  int count;
  bool overlaps(const Span& other) const {
    return first < other.first + other.count && other.first < first + count;
  }
};

void check_registers(const ModbusAxisConfig& axis, Problems& problems) {
  problems.within("speed_register", axis.speed_register, 0, 65536 - axis.speed_words);

  // What the driver writes must not overwrite itself.
  const std::array<Span, 3> written = {
      Span{"control_word_register", axis.control_word_register, 1},
      Span{"target_position_register", axis.target_position_register, 2},
      Span{"speed_register", axis.speed_register, axis.speed_words}};
  for (std::size_t later = 1; later < written.size(); ++later) {
    for (std::size_t earlier = 0; earlier < later; ++earlier) {
      if (written[later].overlaps(written[earlier])) {
        problems.add(written[later].key,
                     std::string("overlaps ") + written[earlier].key + " (both are written)");
      }
    }
  }
  if (axis.status_word.type == axis.actual_position.type &&
      Span{"", axis.actual_position.address, 2}.overlaps(Span{"", axis.status_word.address, 1})) {
    problems.add("actual_position_register", "overlaps status_word_register");
  }
}

void check_bits(const ModbusAxisConfig& axis, Problems& problems) {
  struct Bit {
    const char* key;
    std::optional<int> number;
  };
  const std::array<Bit, 5> bits = {
      Bit{"enabled_bit", axis.enabled_bit}, Bit{"in_position_bit", axis.in_position_bit},
      Bit{"fault_bit", axis.fault_bit}, Bit{"moving_bit", axis.moving_bit},
      Bit{"limit_bit", axis.limit_bit}};
  for (std::size_t index = 0; index < bits.size(); ++index) {
    if (!bits[index].number) continue;
    for (std::size_t earlier = 0; earlier < index; ++earlier) {
      if (bits[earlier].number == bits[index].number) {
        problems.add(bits[index].key, "bit " + std::to_string(*bits[index].number) + " is also " +
                                          bits[earlier].key);
      }
    }
  }
}

void check_sequences(const ModbusAxisConfig& axis, Problems& problems) {
  for (const auto& [key, sequence] :
       {std::pair{"enable_sequence", &axis.enable_sequence},
        std::pair{"disable_sequence", &axis.disable_sequence},
        std::pair{"start_move_sequence", &axis.start_move_sequence},
        std::pair{"halt_sequence", &axis.halt_sequence},
        std::pair{"fault_reset_sequence", &axis.fault_reset_sequence}}) {
    if (sequence->empty()) problems.add(key, "must list at least one control word value");
  }
}

void check_scaling(const ModbusAxisConfig& axis, Problems& problems) {
  if (!(axis.travel_max_deg > axis.travel_min_deg)) {
    problems.add("travel_max_deg",
                 "must be above travel_min_deg (" + number_text(axis.travel_min_deg) + ")");
  }
  constexpr double kInt32Max = std::numeric_limits<std::int32_t>::max();
  const double widest_deg = std::max(std::abs(axis.travel_min_deg), std::abs(axis.travel_max_deg));
  if (std::isfinite(widest_deg) && axis.counts_per_deg > 0.0 &&
      widest_deg * axis.counts_per_deg > kInt32Max) {
    problems.add("counts_per_deg",
                 "times the travel (" + number_text(widest_deg) + " deg) exceeds 32-bit counts");
  }
  const double speed_register_max = axis.speed_words == 1 ? 65535.0 : 4294967295.0;
  if (axis.max_speed_dps * axis.speed_units_per_dps > speed_register_max) {
    problems.add("max_speed_dps",
                 "times speed_units_per_dps exceeds what " + std::to_string(axis.speed_words) +
                     " speed register(s) can hold (" + number_text(speed_register_max) + ")");
  }
}

std::vector<ConfigProblem> bus_problems(const ModbusBusConfig& bus) {
  Problems problems;
  if (bus.transport == ModbusTransport::rtu) {
    if (bus.device.empty()) problems.add("device", "must name the serial port");
    if (std::find(kSupportedBauds.begin(), kSupportedBauds.end(), bus.baud) ==
        kSupportedBauds.end()) {
      std::string rates;
      for (const int rate : kSupportedBauds)
        rates += (rates.empty() ? "" : ", ") + std::to_string(rate);
      problems.add("baud", "must be one of " + rates + " (got " + std::to_string(bus.baud) + ")");
    }
  } else {
    if (bus.host.empty()) problems.add("host", "must name the drive or gateway");
  }
  if (bus.reconnect_max_s < bus.reconnect_min_s) {
    problems.add("reconnect_max_s",
                 "must be at least reconnect_min_s (" + number_text(bus.reconnect_min_s) + ")");
  }
  return problems.list;
}

std::vector<ConfigProblem> axis_problems(const ModbusAxisConfig& axis) {
  Problems problems;
  check_registers(axis, problems);
  check_bits(axis, problems);
  check_sequences(axis, problems);
  check_scaling(axis, problems);
  return problems.list;
}

std::optional<std::string> register_type_name(RegisterType type) {
  return type == RegisterType::input ? "input" : "holding";
}

RegisterType register_type_from(const std::string& name) {
  return name == "input" ? RegisterType::input : RegisterType::holding;
}

config::Key<ModbusAxisConfig> optional_bit(std::string key,
                                           std::optional<int> ModbusAxisConfig::*bit,
                                           std::string doc) {
  return config::integer<ModbusAxisConfig>(
      std::move(key),
      [bit](const ModbusAxisConfig& axis) -> std::optional<long long> {
        if (!(axis.*bit)) return std::nullopt;
        return *(axis.*bit);
      },
      [bit](ModbusAxisConfig& axis, long long value) { axis.*bit = static_cast<int>(value); }, 0,
      15, "", std::move(doc));
}

config::Key<ModbusAxisConfig> words(std::string key,
                                    std::vector<std::uint16_t> ModbusAxisConfig::*sequence,
                                    std::string doc) {
  return config::whole_numbers<ModbusAxisConfig>(
             std::move(key),
             [sequence](const ModbusAxisConfig& axis) {
               return std::vector<double>((axis.*sequence).begin(), (axis.*sequence).end());
             },
             [sequence](ModbusAxisConfig& axis, const std::vector<double>& values) {
               (axis.*sequence).assign(values.begin(), values.end());
             },
             0, 65535, std::move(doc))
      .required();
}

Keys<ModbusBusConfig> bus_keys() {
  using Bus = ModbusBusConfig;
  const NumberRange seconds = NumberRange::positive(600.0);
  return {
      config::choice("transport", &Bus::transport,
                     {{"rtu", ModbusTransport::rtu}, {"tcp", ModbusTransport::tcp}},
                     "RS-485 line or TCP")
          .required(),
      config::text<Bus>(
          "device",
          [](const Bus& bus) -> std::optional<std::string> {
            if (bus.device.empty()) return std::nullopt;
            return bus.device;
          },
          [](Bus& bus, const std::string& device) { bus.device = device; },
          "RTU (required there): the serial port"),
      config::integer("baud", &Bus::baud, 1, 4000000, "bit/s",
                      "RTU: one of the rates libmodbus maps to the port's speeds"),
      config::choice(
          "parity", &Bus::parity,
          {{"none", SerialParity::none}, {"even", SerialParity::even}, {"odd", SerialParity::odd}},
          "RTU: as set on the drives"),
      config::integer("data_bits", &Bus::data_bits, 5, 8, "", "RTU"),
      config::integer("stop_bits", &Bus::stop_bits, 1, 2, "", "RTU"),
      config::boolean("rs485_mode", &Bus::rs485_mode,
                      "RTU: ask the kernel to drive the transceiver's direction (TIOCSRS485)"),
      config::text<Bus>(
          "host",
          [](const Bus& bus) -> std::optional<std::string> {
            if (bus.host.empty()) return std::nullopt;
            return bus.host;
          },
          [](Bus& bus, const std::string& host) { bus.host = host; },
          "TCP (required there): the drive or gateway"),
      config::integer("port", &Bus::port, 1, 65535, "", "TCP"),
      config::number("response_timeout_s", &Bus::response_timeout_s, NumberRange::positive(10.0),
                     "s", "for one whole answer"),
      config::integer("retries", &Bus::retries, 0, 10, "",
                      "further attempts after a timeout or a damaged answer"),
      config::number("poll_period_s", &Bus::poll_period_s, NumberRange::positive(10.0), "s",
                     "status and position of every axis, once per period"),
      config::integer("lost_after_failed_polls", &Bus::lost_after_failed_polls, 1, 1000, "",
                      "an axis is lost after this many failed polls in a row"),
      config::number("lost_after_s", &Bus::lost_after_s, seconds, "s",
                     "or after this long without a good answer"),
      config::number("reconnect_min_s", &Bus::reconnect_min_s, seconds, "s",
                     "the first wait before reopening or asking a lost drive again"),
      config::number("reconnect_max_s", &Bus::reconnect_max_s, seconds, "s",
                     "the wait doubles up to this"),
  };
}

Keys<ModbusAxisConfig> axis_keys() {
  using Axis = ModbusAxisConfig;
  const NumberRange scale = NumberRange::positive(1e9);
  const NumberRange travel = NumberRange::between(-36000.0, 36000.0);
  const auto address = [](std::string key, RegisterRef Axis::*reference, long long max,
                          std::string doc) {
    return config::integer<Axis>(
               std::move(key),
               [reference](const Axis& axis) -> std::optional<long long> {
                 return (axis.*reference).address;
               },
               [reference](Axis& axis, long long value) {
                 (axis.*reference).address = static_cast<int>(value);
               },
               0, max, "", std::move(doc))
        .required();
  };
  const auto type = [](std::string key, RegisterRef Axis::*reference, std::string doc) {
    return config::choice<Axis>(
        std::move(key),
        [reference](const Axis& axis) { return register_type_name((axis.*reference).type); },
        [reference](Axis& axis, const std::string& name) {
          (axis.*reference).type = register_type_from(name);
        },
        {"holding", "input"}, std::move(doc));
  };
  return {
      config::integer("unit_id", &Axis::unit_id, 0, 255, "", "the drive's unit identifier")
          .required(),
      config::integer("control_word_register", &Axis::control_word_register, 0, 65535, "",
                      "holding register the command words go to (0-based)")
          .required(),
      address("status_word_register", &Axis::status_word, 65535, "the status word's register"),
      type("status_word_register_type", &Axis::status_word, "its type"),
      config::integer("target_position_register", &Axis::target_position_register, 0, 65534, "",
                      "signed 32-bit target, two holding registers")
          .required(),
      address("actual_position_register", &Axis::actual_position, 65534,
              "signed 32-bit actual position, two registers"),
      type("actual_position_register_type", &Axis::actual_position, "their type"),
      config::integer("speed_words", &Axis::speed_words, 1, 2, "",
                      "registers of the unsigned speed"),
      config::integer("speed_register", &Axis::speed_register, 0, 65535, "",
                      "the speed's first holding register")
          .required(),
      config::integer<Axis>(
          "fault_code_register",
          [](const Axis& axis) -> std::optional<long long> {
            if (!axis.fault_code) return std::nullopt;
            return axis.fault_code->address;
          },
          [](Axis& axis, long long value) {
            if (!axis.fault_code) axis.fault_code.emplace();
            axis.fault_code->address = static_cast<int>(value);
          },
          0, 65535, "", "read when the fault bit is set; absent: none"),
      config::choice<Axis>(
          "fault_code_register_type",
          [](const Axis& axis) {
            return register_type_name(axis.fault_code ? axis.fault_code->type
                                                      : RegisterType::holding);
          },
          [](Axis& axis, const std::string& name) {
            if (axis.fault_code) axis.fault_code->type = register_type_from(name);
          },
          {"holding", "input"}, "its type"),
      config::choice("word_order", &Axis::word_order,
                     {{"high_first", WordOrder::high_first}, {"low_first", WordOrder::low_first}},
                     "of every 32-bit value"),
      config::number("counts_per_deg", &Axis::counts_per_deg, scale, "counts/deg",
                     "position counts per degree of the joint")
          .required(),
      config::number("speed_units_per_dps", &Axis::speed_units_per_dps, scale, "",
                     "speed register units per deg/s")
          .required(),
      config::number("max_speed_dps", &Axis::max_speed_dps, NumberRange::positive(3600.0), "deg/s",
                     "speeds are capped to this"),
      config::number("travel_min_deg", &Axis::travel_min_deg, travel, "deg",
                     "move targets are clamped to the travel"),
      config::number("travel_max_deg", &Axis::travel_max_deg, travel, "deg", "its other end"),
      config::number("in_position_tolerance_deg", &Axis::in_position_tolerance_deg,
                     NumberRange::positive(360.0), "deg",
                     "settled also needs the position this close to the target"),
      config::integer("enabled_bit", &Axis::enabled_bit, 0, 15, "", "status word bit").required(),
      config::integer("in_position_bit", &Axis::in_position_bit, 0, 15, "", "status word bit")
          .required(),
      config::integer("fault_bit", &Axis::fault_bit, 0, 15, "", "status word bit").required(),
      optional_bit("moving_bit", &Axis::moving_bit, "status word bit; absent: none"),
      optional_bit("limit_bit", &Axis::limit_bit,
                   "status word bit, set: limit reached; absent: none"),
      words("enable_sequence", &Axis::enable_sequence, "control words written to enable"),
      words("disable_sequence", &Axis::disable_sequence, "to disable"),
      words("start_move_sequence", &Axis::start_move_sequence,
            "to start a move, after target and speed"),
      words("halt_sequence", &Axis::halt_sequence, "to halt"),
      words("fault_reset_sequence", &Axis::fault_reset_sequence, "to reset a fault"),
      config::number("sequence_step_delay_s", &Axis::sequence_step_delay_s,
                     NumberRange::between(0.0, 1.0), "s", "between the values of one sequence"),
      config::boolean("use_write_single_register", &Axis::use_write_single_register,
                      "one-register values with function 6; false: function 16 for everything"),
  };
}

}  // namespace

const config::Tables<ModbusBusConfig>& modbus_bus_tables() {
  static const config::Tables<ModbusBusConfig> tables{{"", "docs/hardware-modbus.md", bus_keys()}};
  return tables;
}

const config::Tables<ModbusAxisConfig>& modbus_axis_tables() {
  static const config::Tables<ModbusAxisConfig> tables{
      {"", "docs/hardware-modbus.md", axis_keys()}};
  return tables;
}

std::vector<config::KeyProblem> validate_keys(const ModbusBusConfig& bus) {
  std::vector<ConfigProblem> problems = config::check_tables(modbus_bus_tables(), bus);
  const std::vector<ConfigProblem> rules = bus_problems(bus);
  problems.insert(problems.end(), rules.begin(), rules.end());
  return problems;
}

std::vector<config::KeyProblem> validate_keys(const ModbusAxisConfig& axis) {
  std::vector<ConfigProblem> problems = config::check_tables(modbus_axis_tables(), axis);
  const std::vector<ConfigProblem> rules = axis_problems(axis);
  problems.insert(problems.end(), rules.begin(), rules.end());
  return problems;
}

std::vector<config::KeyProblem> validate_keys(const ModbusBusConfig& bus,
                                              const std::vector<ModbusAxisConfig>& axes) {
  Problems problems;
  if (axes.empty()) problems.add("axes", "a bus needs at least one axis");
  for (std::size_t index = 0; index < axes.size(); ++index) {
    const ModbusAxisConfig& axis = axes[index];
    // On a serial line 0 is the broadcast address and 248 up are reserved.
    if (bus.transport == ModbusTransport::rtu && (axis.unit_id < 1 || axis.unit_id > 247)) {
      problems.add(axis.name + ".unit_id", "must be from 1 to 247 on an RTU bus (got " +
                                               std::to_string(axis.unit_id) + ")");
    }
    // libmodbus refuses 248 to 254 as a TCP unit identifier; 255 is "the device itself".
    if (bus.transport == ModbusTransport::tcp && axis.unit_id > 247 && axis.unit_id != 255) {
      problems.add(axis.name + ".unit_id", "must be from 0 to 247, or 255, on a TCP bus (got " +
                                               std::to_string(axis.unit_id) + ")");
    }
    for (std::size_t earlier = 0; earlier < index; ++earlier) {
      if (axes[earlier].unit_id == axis.unit_id) {
        problems.add(axis.name + ".unit_id", "unit " + std::to_string(axis.unit_id) + " is also " +
                                                 axes[earlier].name + " on the same bus");
      }
    }
  }
  return problems.list;
}

std::vector<std::string> validate(const ModbusBusConfig& bus) {
  return config::as_lines(validate_keys(bus));
}

std::vector<std::string> validate(const ModbusAxisConfig& axis) {
  return config::as_lines(validate_keys(axis));
}

std::vector<std::string> validate(const ModbusBusConfig& bus,
                                  const std::vector<ModbusAxisConfig>& axes) {
  return config::as_lines(validate_keys(bus, axes));
}

}  // namespace firetrack::drivers
