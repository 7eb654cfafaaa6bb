#pragma once
// Digital inputs (fire-alarm relay, e-stop, water-flow switch) and outputs
// (valve, pump, relays to the fire panel) as electrical levels. What a level
// means (which one is "active", debouncing, fail-safe wiring) is decided by
// the control code from its configuration, in one place, so that a driver
// never inverts a line a second time.

#include <string>

namespace firetrack::hal {

struct InputReading {
  bool high = false;
  // The line could not be read (device gone, bus error). The control code
  // treats an unreadable safety input as its unsafe state.
  bool readable = true;
};

class DigitalIn {
 public:
  virtual ~DigitalIn() = default;
  virtual InputReading read() const = 0;
  // Why the line could not be read last, for the fault record; empty when
  // it could.
  virtual std::string error() const { return {}; }
};

class DigitalOut {
 public:
  virtual ~DigitalOut() = default;
  // Drives the line high or low; returns false where the write failed.
  virtual bool write(bool high) = 0;
  // Why the last write failed, for the fault record.
  virtual std::string error() const { return {}; }
};

}  // namespace firetrack::hal
