#pragma once
// A servo drive for the driver's tests: the registers of a ModbusAxisConfig
// in a libmodbus mapping, a position loop that moves at the commanded speed,
// and a control word whose bits mean, in this simulated drive:
//   bit 0 enable (level), bit 1 start move (rising edge),
//   bit 2 halt (level), bit 3 fault reset (rising edge).
// Its own word-order and scaling code is written apart from the driver's,
// so that a mistake in one does not hide in the other.

#include <modbus/modbus.h>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <vector>

#include "firetrack/drivers/modbus/modbus_config.hpp"

namespace firetrack::drivers::testing {

class DriveSimulator {
 public:
  static constexpr std::uint16_t kEnableBit = 1U << 0;
  static constexpr std::uint16_t kStartBit = 1U << 1;
  static constexpr std::uint16_t kHaltBit = 1U << 2;
  static constexpr std::uint16_t kResetBit = 1U << 3;

  explicit DriveSimulator(const ModbusAxisConfig& config);
  ~DriveSimulator();
  DriveSimulator(const DriveSimulator&) = delete;
  DriveSimulator& operator=(const DriveSimulator&) = delete;

  // Serves one request: brings the model to now, lets `reply` use the
  // mapping, then reacts to registers the request wrote.
  template <typename Reply>
  int serve(Reply reply, int function, int address, int count) {
    std::lock_guard lock(mutex_);
    advance_locked();
    const int result = reply(mapping_);
    if (function == MODBUS_FC_WRITE_SINGLE_REGISTER) count = 1;
    if (function == MODBUS_FC_WRITE_SINGLE_REGISTER ||
        function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS) {
      after_write_locked(address, count);
    }
    publish_locked();
    return result;
  }
  void advance();

  // The drive faults (enable drops, motion stops) with `code` in the fault
  // register; the cause stays until clear_fault_cause().
  void inject_fault(std::uint16_t code);
  void clear_fault_cause();
  void set_position_deg(double position_deg);
  void set_limit(bool active);

  double position_deg() const;
  double target_deg() const;
  double speed_dps() const;
  bool enabled() const;
  bool moving() const;
  bool faulted() const;
  std::vector<std::uint16_t> control_words() const;  // every value written, in order
  std::uint16_t raw_register(RegisterType type, int address) const;

 private:
  void advance_locked();
  void after_write_locked(int address, int count);
  void on_control_word_locked(std::uint16_t word);
  void publish_locked();
  std::uint16_t* cell_locked(RegisterType type, int address) const;

  const ModbusAxisConfig config_;
  mutable std::mutex mutex_;
  modbus_mapping_t* mapping_ = nullptr;
  std::chrono::steady_clock::time_point last_advance_;
  double position_counts_ = 0.0;
  double target_counts_ = 0.0;
  double speed_counts_per_s_ = 0.0;
  bool enabled_ = false;
  bool moving_ = false;
  bool fault_ = false;
  bool fault_cause_ = false;
  bool limit_ = false;
  std::uint16_t fault_code_ = 0;
  std::uint16_t control_word_ = 0;
  std::vector<std::uint16_t> control_words_;
};

}  // namespace firetrack::drivers::testing
