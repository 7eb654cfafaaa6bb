#pragma once
// One Modbus bus (an RS-485 line or a TCP connection) and the servo axes on
// it. One libmodbus context and one thread serve every axis in turn: the
// thread polls status and position once per period, writes a command when
// an axis's mailbox changes, and publishes each axis's status under a mutex.
// The hal::Axis methods only touch the mailbox and the snapshot, so they
// return at once whatever the line is doing. Two drives on one RS-485 line
// (different unit ids) are one bus with two axes; drives on separate lines
// or hosts are separate buses.
//
// Each axis follows its latest requests whenever the drive can take them:
// a move or halt goes out once the drive reports enabled and not faulted,
// and again after it was disabled, faulted or the port was reopened; a
// fault reset only to a drive that reports a fault. Motion commands to an
// axis not asked to be enabled are dropped, and disable() leaves it to hold.

#include <cstddef>
#include <memory>
#include <vector>

#include "firetrack/drivers/modbus/modbus_config.hpp"
#include "firetrack/drivers/modbus/modbus_counters.hpp"
#include "firetrack/hal/axis.hpp"
#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers {

class ModbusBus {
 public:
  // Checks the settings (throws std::invalid_argument listing every problem)
  // and starts the bus thread, which opens the port and keeps reopening it.
  // Poll periods, lost_after_s, reconnect back-off and the status time
  // stamps are on `clock`, which outlives the bus; libmodbus's response
  // timeout is its own (real time, in the socket's select).
  ModbusBus(ModbusBusConfig bus, std::vector<ModbusAxisConfig> axes, const hal::Clock& clock);
  // Stops the thread (within one response timeout) and closes the port.
  ~ModbusBus();

  ModbusBus(const ModbusBus&) = delete;
  ModbusBus& operator=(const ModbusBus&) = delete;

  std::size_t axis_count() const;
  // In the order of the configurations given; valid while the bus lives.
  hal::Axis& axis(std::size_t index);

  ModbusRequestCounters counters(std::size_t axis_index) const;
  ModbusLinkCounters link_counters() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace firetrack::drivers
