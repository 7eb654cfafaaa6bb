#pragma once
// The BMS Modbus register map, version kBmsMapVersion (docs/modbus.md is
// its description for integrators; this header is the source of truth).
// The status block is readable as holding registers (function 3) and as
// input registers (function 4) at the same addresses; 32-bit values take
// two registers, the high word first.

#include <array>
#include <cstdint>

#include "firetrack/app/bms/status_snapshot.hpp"

namespace firetrack::app::bms {

namespace reg {
inline constexpr int map_version = 0;
inline constexpr int status_count = 1;  // how many status registers this version has
inline constexpr int heartbeat = 2;     // uint32
inline constexpr int state = 4;
inline constexpr int fault_bits = 5;
inline constexpr int flags = 6;  // validity bits, see kFlag*
inline constexpr int alarm = 7;
inline constexpr int estop = 8;
inline constexpr int maintenance = 9;
inline constexpr int valve_open = 10;
inline constexpr int pump_on = 11;
inline constexpr int water_flow = 12;
inline constexpr int water_kept_in_fault = 13;
inline constexpr int fires_confirmed = 14;
inline constexpr int fires_out = 15;
inline constexpr int fire_x_cm = 16;  // int16
inline constexpr int fire_y_cm = 17;  // int16
inline constexpr int landing_x_cm = 18;
inline constexpr int landing_y_cm = 19;
inline constexpr int landing_error_cm = 20;
inline constexpr int theta1_cdeg = 21;  // int32
inline constexpr int theta2_cdeg = 23;  // int32
inline constexpr int cycle_p50_us = 25;
inline constexpr int cycle_p99_us = 27;
inline constexpr int cycle_max_us = 29;
inline constexpr int overruns = 31;
inline constexpr int uptime_s = 33;
inline constexpr int incidents = 35;
inline constexpr int commands_enabled = 37;
inline constexpr int last_command = 38;
inline constexpr int last_command_result = 39;
inline constexpr int command_sequence = 40;
inline constexpr int test_shot_phase = 41;
inline constexpr int test_shots_fired = 42;
inline constexpr int test_shots_planned = 43;
inline constexpr int aim_map_bins = 44;
inline constexpr int faults_present = 45;
inline constexpr int illegal_transitions = 46;
inline constexpr int daemon_warnings = 47;
inline constexpr int warnings = 48;            // bits, see kWarning*
inline constexpr int fires_out_of_reach = 49;  // count
inline constexpr int jet_reach_dm = 50;        // 0.1 m
inline constexpr int status_end = 51;          // one past the last status register

// The one writable register (functions 6 and 16); reads as 0.
inline constexpr int command = 100;
}  // namespace reg

inline constexpr int kStatusRegisterCount = reg::status_end;

// Bits of the flags register.
inline constexpr std::uint16_t kFlagPublished = 1U << 0;  // the control loop has published
inline constexpr std::uint16_t kFlagFireValid = 1U << 1;
inline constexpr std::uint16_t kFlagLandingValid = 1U << 2;
inline constexpr std::uint16_t kFlagLandingErrorValid = 1U << 3;

// Bits of the warnings register: conditions that need someone, with the
// water left as it is (docs/reach.md).
inline constexpr std::uint16_t kWarningWaterNotReaching = 1U << 0;
inline constexpr std::uint16_t kWarningFireOutOfReach = 1U << 1;

using StatusRegisters = std::array<std::uint16_t, kStatusRegisterCount>;

StatusRegisters encode_status_registers(const StatusSnapshot& snapshot);

// Reassembling values from registers, for clients and tests.
inline std::uint32_t uint32_at(const std::uint16_t* registers, int address) {
  return (static_cast<std::uint32_t>(registers[address]) << 16) | registers[address + 1];
}
inline std::int32_t int32_at(const std::uint16_t* registers, int address) {
  return static_cast<std::int32_t>(uint32_at(registers, address));
}
inline std::int16_t int16_at(const std::uint16_t* registers, int address) {
  return static_cast<std::int16_t>(registers[address]);
}

}  // namespace firetrack::app::bms
