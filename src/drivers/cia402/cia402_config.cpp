#include "firetrack/drivers/cia402/cia402_config.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace firetrack::drivers {

namespace {

using config::NumberRange;

using Problem = config::KeyProblem;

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

void check_rules(const Cia402AxisConfig& config, std::vector<Problem>& problems) {
  const double cpd = config.counts_per_deg;
  if (config.interface.empty()) problems.push_back({"interface", "must name a CAN interface"});
  if (!(cpd > 0.0)) return;  // out of its range, and reported as such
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
}

}  // namespace

const config::Tables<Cia402AxisConfig>& cia402_axis_tables() {
  using Axis = Cia402AxisConfig;
  const NumberRange rate = NumberRange::positive(1e6);
  static const config::Tables<Axis> tables{{
      "",
      "docs/hardware-cia402.md",
      {
          config::text("interface", &Axis::interface, "SocketCAN interface, e.g. can0").required(),
          config::integer("node_id", &Axis::node_id, 1, 127, "", "the drive's CANopen node id")
              .required(),
          config::number("counts_per_deg", &Axis::counts_per_deg, NumberRange::positive(1e9),
                         "counts/deg", "encoder counts per degree of the joint (gearbox included)")
              .required(),
          config::number("max_speed_dps", &Axis::max_speed_dps, NumberRange::positive(3600.0),
                         "deg/s", "profile velocity 0x6081; caps move_to and jog speeds"),
          config::number("acceleration_dps2", &Axis::acceleration_dps2, rate, "deg/s^2",
                         "profile acceleration 0x6083"),
          config::number("deceleration_dps2", &Axis::deceleration_dps2, rate, "deg/s^2",
                         "profile deceleration 0x6084 (halt too); absent: acceleration_dps2"),
          config::number("quick_stop_deceleration_dps2", &Axis::quick_stop_deceleration_dps2, rate,
                         "deg/s^2",
                         "quick stop deceleration 0x6085; absent: twice deceleration_dps2"),
          config::number("position_tolerance_deg", &Axis::position_tolerance_deg,
                         NumberRange::positive(10.0), "deg",
                         "position window 0x6067, and what settled allows"),
          config::integer("position_window_time_ms", &Axis::position_window_time_ms, 0, 65535, "ms",
                          "position window time 0x6068"),
          config::number("standstill_speed_dps", &Axis::standstill_speed_dps,
                         NumberRange::positive(100.0), "deg/s",
                         "below this the axis counts as still"),
          config::integer("heartbeat_period_ms", &Axis::heartbeat_period_ms, 10, 10000, "ms",
                          "the drive's heartbeat 0x1017"),
          config::number("heartbeat_timeout_factor", &Axis::heartbeat_timeout_factor,
                         NumberRange{1.0, 100.0, true, false}, "",
                         "a heartbeat is missed after the period times this"),
          config::integer("sdo_timeout_ms", &Axis::sdo_timeout_ms, 10, 10000, "ms",
                          "an SDO answer's deadline"),
          config::integer("state_transition_timeout_ms", &Axis::state_transition_timeout_ms, 50,
                          60000, "ms", "each power transition and handshake half"),
          config::choice(
              "pdo_mapping", &Axis::pdo_mapping,
              {{"write", PdoMapping::write}, {"preconfigured", PdoMapping::preconfigured}},
              "the driver maps the PDOs at set-up, or checks the drive's own mapping"),
          config::integer("tpdo_event_timer_ms", &Axis::tpdo_event_timer_ms, 1, 10000, "ms",
                          "TPDO1 at least this often (0x1800:05)"),
          config::number("tpdo_inhibit_time_ms", &Axis::tpdo_inhibit_time_ms,
                         NumberRange::between(0.0, 100.0), "ms",
                         "TPDO1 at most this often (0x1800:03)"),
          config::integer("cycle_period_ms", &Axis::cycle_period_ms, 1, 1000, "ms",
                          "the bus thread's cycle: RPDO1 at least this often"),
      },
  }};
  return tables;
}

std::vector<config::KeyProblem> validate_keys(const Cia402AxisConfig& config) {
  std::vector<Problem> problems = config::check_tables(cia402_axis_tables(), config);
  check_rules(config, problems);
  return problems;
}

std::vector<std::string> validate(const Cia402AxisConfig& config) {
  return config::as_lines(validate_keys(config));
}

}  // namespace firetrack::drivers
