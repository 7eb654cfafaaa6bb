#include "config_rules.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace firetrack::drivers {
namespace modbus_detail {
namespace {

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
  void positive(const char* key, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) add(key, "must be positive");
  }
  void non_negative(const char* key, double value) {
    if (!(value >= 0.0) || !std::isfinite(value)) add(key, "must be zero or more");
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
  problems.within("control_word_register", axis.control_word_register, 0, 65535);
  problems.within("status_word_register", axis.status_word.address, 0, 65535);
  problems.within("target_position_register", axis.target_position_register, 0, 65534);
  problems.within("actual_position_register", axis.actual_position.address, 0, 65534);
  problems.within("speed_words", axis.speed_words, 1, 2);
  problems.within("speed_register", axis.speed_register, 0, 65536 - axis.speed_words);
  if (axis.fault_code) problems.within("fault_code_register", axis.fault_code->address, 0, 65535);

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
    problems.within(bits[index].key, *bits[index].number, 0, 15);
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
  problems.non_negative("sequence_step_delay_s", axis.sequence_step_delay_s);
  if (axis.sequence_step_delay_s > 1.0) problems.add("sequence_step_delay_s", "must be at most 1");
}

void check_scaling(const ModbusAxisConfig& axis, Problems& problems) {
  problems.positive("counts_per_deg", axis.counts_per_deg);
  problems.positive("speed_units_per_dps", axis.speed_units_per_dps);
  problems.positive("max_speed_dps", axis.max_speed_dps);
  problems.positive("in_position_tolerance_deg", axis.in_position_tolerance_deg);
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

}  // namespace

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
    problems.within("data_bits", bus.data_bits, 5, 8);
    problems.within("stop_bits", bus.stop_bits, 1, 2);
  } else {
    if (bus.host.empty()) problems.add("host", "must name the drive or gateway");
    problems.within("port", bus.port, 1, 65535);
  }
  problems.positive("response_timeout_s", bus.response_timeout_s);
  problems.within("retries", bus.retries, 0, 10);
  problems.positive("poll_period_s", bus.poll_period_s);
  problems.within("lost_after_failed_polls", bus.lost_after_failed_polls, 1, 1000);
  problems.positive("lost_after_s", bus.lost_after_s);
  problems.positive("reconnect_min_s", bus.reconnect_min_s);
  problems.positive("reconnect_max_s", bus.reconnect_max_s);
  if (bus.reconnect_max_s < bus.reconnect_min_s) {
    problems.add("reconnect_max_s",
                 "must be at least reconnect_min_s (" + number_text(bus.reconnect_min_s) + ")");
  }
  return problems.list;
}

std::vector<ConfigProblem> axis_problems(const ModbusAxisConfig& axis) {
  Problems problems;
  problems.within("unit_id", axis.unit_id, 0, 255);
  check_registers(axis, problems);
  check_bits(axis, problems);
  check_sequences(axis, problems);
  check_scaling(axis, problems);
  return problems.list;
}

std::vector<ConfigProblem> shared_bus_problems(const ModbusBusConfig& bus,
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

}  // namespace modbus_detail

namespace {

std::vector<std::string> as_lines(const std::vector<modbus_detail::ConfigProblem>& problems) {
  std::vector<std::string> lines;
  lines.reserve(problems.size());
  for (const auto& problem : problems) lines.push_back(problem.key + ": " + problem.message);
  return lines;
}

}  // namespace

std::vector<std::string> validate(const ModbusBusConfig& bus) {
  return as_lines(modbus_detail::bus_problems(bus));
}

std::vector<std::string> validate(const ModbusAxisConfig& axis) {
  return as_lines(modbus_detail::axis_problems(axis));
}

std::vector<std::string> validate(const ModbusBusConfig& bus,
                                  const std::vector<ModbusAxisConfig>& axes) {
  return as_lines(modbus_detail::shared_bus_problems(bus, axes));
}

}  // namespace firetrack::drivers
