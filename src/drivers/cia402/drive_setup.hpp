#pragma once
// The set-up sequence of one drive, run by the bus thread before the drive
// is used (and again after a communication fault is reset): NMT
// pre-operational, identity, heartbeat, PDO mapping, profile position mode
// and its profile, NMT start.

#include <cstdint>
#include <functional>
#include <string>

#include "firetrack/common/expected.hpp"
#include "firetrack/drivers/cia402/can_transport.hpp"
#include "firetrack/drivers/cia402/cia402_config.hpp"
#include "firetrack/drivers/cia402/sdo_client.hpp"
#include "firetrack/hal/axis.hpp"

namespace firetrack::drivers {

struct DriveIdentity {
  std::uint32_t device_type = 0;  // 0x1000
  std::string device_name;        // 0x1008, where the drive has one
  std::uint16_t statusword = 0;   // 0x6041 when the set-up ended
  std::int32_t position_counts = 0;
  std::uint32_t profile_velocity = 0;  // what 0x6081 holds now
};

struct SetupFailure {
  // communication_lost for a node that does not answer, drive_fault for
  // one that refuses a value (SDO abort, wrong mapping, wrong mode).
  hal::AxisFault fault = hal::AxisFault::communication_lost;
  std::string message;  // "set-up of node 3: writing 0x6060:00 (mode of operation): ..."
};

// Profile velocity, acceleration and the like in counts (the drive's units
// with the factor group at its defaults).
std::uint32_t to_counts(double value_deg, double counts_per_deg);

// The wait for the mode of operation is on `clock`.
Expected<DriveIdentity, SetupFailure> set_up_drive(canopen::SdoClient& sdo, CanTransport& transport,
                                                   const Cia402AxisConfig& config,
                                                   const hal::Clock& clock,
                                                   const std::function<bool()>& stop_requested);

}  // namespace firetrack::drivers
