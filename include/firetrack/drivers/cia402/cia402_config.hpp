#pragma once
// The settings of one CiA 402 axis (one drive, one CANopen node), read from
// its table of the [devices] section. docs/hardware-cia402.md explains
// every key.

#include <string>
#include <vector>

#include "firetrack/config/config_keys.hpp"

namespace firetrack::drivers {

enum class PdoMapping {
  write,          // the driver maps RPDO1 and TPDO1 by SDO at every set-up
  preconfigured,  // the drive holds the mapping already; the driver checks it
};

struct Cia402AxisConfig {
  std::string interface = "can0";
  int node_id = 1;                              // 1..127
  double counts_per_deg = 0.0;                  // encoder counts per degree of the joint
  double max_speed_dps = 60.0;                  // 0x6081 at set-up; caps move_to speeds
  double acceleration_dps2 = 120.0;             // 0x6083
  double deceleration_dps2 = 120.0;             // 0x6084 (halt uses it too)
  double quick_stop_deceleration_dps2 = 240.0;  // 0x6085
  double position_tolerance_deg = 0.05;         // 0x6067, and what `settled` allows
  int position_window_time_ms = 20;             // 0x6068
  double standstill_speed_dps = 0.5;            // below this the axis counts as still
  int heartbeat_period_ms = 100;                // 0x1017, the drive's heartbeat
  double heartbeat_timeout_factor = 3.0;        // missed after period times this
  int sdo_timeout_ms = 200;
  int state_transition_timeout_ms = 1000;  // each power transition and handshake half
  PdoMapping pdo_mapping = PdoMapping::write;
  int tpdo_event_timer_ms = 20;       // 0x1800:05, TPDO1 at least this often
  double tpdo_inhibit_time_ms = 1.0;  // 0x1800:03, TPDO1 at most this often
  int cycle_period_ms = 10;           // the bus thread's cycle: RPDO1 at least this often
};

// The axis table's keys, each with its range, unit and doc; the defaults
// are the initialisers above.
const config::Tables<Cia402AxisConfig>& cia402_axis_tables();

// Every problem: values outside their keys' ranges (for a struct built in
// code), then the rules across keys. Empty when valid.
std::vector<config::KeyProblem> validate_keys(const Cia402AxisConfig& config);
// The same as "key: message" lines.
std::vector<std::string> validate(const Cia402AxisConfig& config);

}  // namespace firetrack::drivers
