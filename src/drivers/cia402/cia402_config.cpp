#include "firetrack/drivers/cia402/cia402_config.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace firetrack::drivers {

namespace {

using config::NumberRange;
using config::TableReader;

struct Problem {
  std::string key;
  std::string message;
};

std::string number_text(double value) {
  std::string text = std::to_string(value);
  text.erase(text.find_last_not_of('0') + 1);
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

// A rate in degrees that the drive takes as counts in a 32-bit object.
void check_counts(std::vector<Problem>& problems, const char* key, double value_deg,
                  double counts_per_deg, const char* object) {
  const double counts = value_deg * counts_per_deg;
  constexpr double kMax = std::numeric_limits<std::uint32_t>::max();
  if (counts < 1.0 || counts > kMax) {
    problems.push_back({key, "times counts_per_deg is " + number_text(std::round(counts)) +
                                 " counts, outside what " + object + " holds (1 to 4294967295)"});
  }
}

std::vector<Problem> problems_of(const Cia402AxisConfig& config) {
  std::vector<Problem> problems;
  const double cpd = config.counts_per_deg;
  if (!(cpd > 0.0)) return problems;  // reported by the reader already
  check_counts(problems, "max_speed_dps", config.max_speed_dps, cpd, "0x6081");
  check_counts(problems, "acceleration_dps2", config.acceleration_dps2, cpd, "0x6083");
  check_counts(problems, "deceleration_dps2", config.deceleration_dps2, cpd, "0x6084");
  check_counts(problems, "quick_stop_deceleration_dps2", config.quick_stop_deceleration_dps2, cpd,
               "0x6085");
  check_counts(problems, "position_tolerance_deg", config.position_tolerance_deg, cpd, "0x6067");
  const double heartbeat_timeout_ms = config.heartbeat_period_ms * config.heartbeat_timeout_factor;
  if (heartbeat_timeout_ms <= 2.0 * config.tpdo_event_timer_ms) {
    problems.push_back({"tpdo_event_timer_ms",
                        "must be under half of heartbeat_period_ms x heartbeat_timeout_factor (" +
                            number_text(heartbeat_timeout_ms) +
                            " ms): a missing TPDO1 is judged by that deadline"});
  }
  if (heartbeat_timeout_ms <= 2.0 * config.cycle_period_ms) {
    problems.push_back({"cycle_period_ms",
                        "must be under half of heartbeat_period_ms x heartbeat_timeout_factor (" +
                            number_text(heartbeat_timeout_ms) + " ms)"});
  }
  if (config.tpdo_inhibit_time_ms >= config.tpdo_event_timer_ms) {
    problems.push_back({"tpdo_inhibit_time_ms", "must be shorter than tpdo_event_timer_ms"});
  }
  return problems;
}

int read_int(TableReader& table, std::string_view key, int current, int min, int max) {
  return static_cast<int>(table.integer_or(key, current, min, max));
}

}  // namespace

Cia402AxisConfig read_cia402_axis_config(TableReader& table) {
  Cia402AxisConfig config;
  config.interface = table.required_string("interface");
  config.node_id = static_cast<int>(table.required_integer("node_id", 1, 127));
  config.counts_per_deg = table.required_number("counts_per_deg", NumberRange::positive(1e9));
  config.max_speed_dps =
      table.number_or("max_speed_dps", config.max_speed_dps, NumberRange::positive(3600.0));
  config.acceleration_dps2 =
      table.number_or("acceleration_dps2", config.acceleration_dps2, NumberRange::positive(1e6));
  // Deceleration defaults to the acceleration, quick stop to twice that.
  config.deceleration_dps2 =
      table.number_or("deceleration_dps2", config.acceleration_dps2, NumberRange::positive(1e6));
  config.quick_stop_deceleration_dps2 = table.number_or(
      "quick_stop_deceleration_dps2", 2.0 * config.deceleration_dps2, NumberRange::positive(1e6));
  config.position_tolerance_deg = table.number_or(
      "position_tolerance_deg", config.position_tolerance_deg, NumberRange::positive(10.0));
  config.position_window_time_ms =
      read_int(table, "position_window_time_ms", config.position_window_time_ms, 0, 65535);
  config.standstill_speed_dps = table.number_or("standstill_speed_dps", config.standstill_speed_dps,
                                                NumberRange::positive(100.0));
  config.heartbeat_period_ms =
      read_int(table, "heartbeat_period_ms", config.heartbeat_period_ms, 10, 10000);
  config.heartbeat_timeout_factor =
      table.number_or("heartbeat_timeout_factor", config.heartbeat_timeout_factor,
                      NumberRange{1.0, 100.0, true, false});
  config.sdo_timeout_ms = read_int(table, "sdo_timeout_ms", config.sdo_timeout_ms, 10, 10000);
  config.state_transition_timeout_ms =
      read_int(table, "state_transition_timeout_ms", config.state_transition_timeout_ms, 50, 60000);
  config.pdo_mapping =
      table.choice_or("pdo_mapping", "write", {"write", "preconfigured"}) == "preconfigured"
          ? PdoMapping::preconfigured
          : PdoMapping::write;
  config.tpdo_event_timer_ms =
      read_int(table, "tpdo_event_timer_ms", config.tpdo_event_timer_ms, 1, 10000);
  config.tpdo_inhibit_time_ms = table.number_or("tpdo_inhibit_time_ms", config.tpdo_inhibit_time_ms,
                                                NumberRange::between(0.0, 100.0));
  config.cycle_period_ms = read_int(table, "cycle_period_ms", config.cycle_period_ms, 1, 1000);
  for (Problem& problem : problems_of(config)) {
    table.report(problem.key, std::move(problem.message));
  }
  table.reject_unknown_keys();
  return config;
}

std::vector<std::string> validate(const Cia402AxisConfig& config) {
  std::vector<std::string> messages;
  if (config.interface.empty()) messages.push_back("interface: must name a CAN interface");
  if (config.node_id < 1 || config.node_id > 127) messages.push_back("node_id: must be 1 to 127");
  if (!(config.counts_per_deg > 0.0)) messages.push_back("counts_per_deg: must be positive");
  if (!(config.heartbeat_timeout_factor > 1.0)) {
    messages.push_back("heartbeat_timeout_factor: must be greater than 1");
  }
  if (config.heartbeat_period_ms <= 0 || config.sdo_timeout_ms <= 0 ||
      config.state_transition_timeout_ms <= 0 || config.cycle_period_ms <= 0 ||
      config.tpdo_event_timer_ms <= 0) {
    messages.push_back(
        "heartbeat_period_ms, sdo_timeout_ms, state_transition_timeout_ms, cycle_period_ms, "
        "tpdo_event_timer_ms: must be positive");
  }
  for (const Problem& problem : problems_of(config)) {
    messages.push_back(problem.key + ": " + problem.message);
  }
  return messages;
}

}  // namespace firetrack::drivers
