#pragma once
// One libmodbus context: opening and closing the port or connection, and
// register requests with retries, each failed attempt counted by its kind
// (timeout, CRC error, exception by code, invalid answer, transport error)
// and described in words. Used by the bus thread only.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "firetrack/drivers/modbus/modbus_config.hpp"
#include "firetrack/drivers/modbus/modbus_counters.hpp"

struct _modbus;

namespace firetrack::drivers::modbus_detail {

enum class Failure {
  none,
  timeout,
  crc_error,
  invalid_answer,
  exception,
  transport,  // the port or connection failed: close and reopen
};

struct RequestResult {
  Failure failure = Failure::none;
  std::string message;  // what failed, for fault_detail and the log
  // The port or connection cannot be trusted any more: close and reopen.
  bool reopen = false;
  bool ok() const { return failure == Failure::none; }
};

// What an errno left by libmodbus means.
Failure classify_error(int error_number);
// "exception 2 (illegal data address)"
std::string describe_exception(int exception_code);

class ModbusLink {
 public:
  // Throws std::invalid_argument where libmodbus refuses the settings.
  explicit ModbusLink(const ModbusBusConfig& config);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  // Opens the port or connection; false with `error` set where it fails.
  bool connect(std::string& error);
  void close();
  bool connected() const { return connected_; }
  // The serial device or host:port, for messages.
  const std::string& name() const { return name_; }

  RequestResult read(int unit_id, RegisterType type, int address, int count, std::uint16_t* words,
                     ModbusRequestCounters& counters);
  // Function 6 for one word where `single_register_function`, else 16.
  RequestResult write(int unit_id, int address, const std::vector<std::uint16_t>& words,
                      bool single_register_function, ModbusRequestCounters& counters);

 private:
  template <typename Request>
  RequestResult run(int unit_id, const std::string& what, int expected, Request request,
                    ModbusRequestCounters& counters);
  void count_failure(int error_number, ModbusRequestCounters& counters) const;
  void drain_input();

  struct ContextDeleter {
    void operator()(_modbus* context) const;
  };
  std::unique_ptr<_modbus, ContextDeleter> context_;
  const ModbusBusConfig config_;
  std::string name_;
  bool connected_ = false;
  // Whatever a port held before it was opened is flushed before the first
  // request; after a failed request the input is drained at once.
  bool input_dirty_ = false;
  bool rs485_refusal_logged_ = false;
};

}  // namespace firetrack::drivers::modbus_detail
