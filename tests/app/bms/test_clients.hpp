#pragma once
// The other side of the BMS server in its tests: a libmodbus client (what a
// BMS would use), a raw socket (for what no client library would send), and
// a bounded wait, so that a broken server fails a test instead of hanging it.

#include <modbus/modbus.h>

#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

namespace firetrack::app::bms::testing {

constexpr std::chrono::seconds kDeadline{5};

template <typename Condition>
bool wait_for(Condition condition, std::chrono::milliseconds deadline = kDeadline) {
  const auto give_up = std::chrono::steady_clock::now() + deadline;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= give_up) return condition();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// A libmodbus TCP client on 127.0.0.1, with a response timeout of
// kDeadline so that a missing answer fails rather than hangs.
class ModbusClient {
 public:
  explicit ModbusClient(int port);
  ~ModbusClient();
  ModbusClient(const ModbusClient&) = delete;
  ModbusClient& operator=(const ModbusClient&) = delete;

  bool connected() const { return connected_; }
  // On failure: false, and error() is libmodbus's errno (EMBXILFUN...).
  bool read_holding(int address, int count, std::vector<std::uint16_t>& values);
  bool read_input(int address, int count, std::vector<std::uint16_t>& values);
  bool write_register(int address, int value);
  bool write_registers(int address, const std::vector<std::uint16_t>& values);
  int error() const { return error_; }

 private:
  modbus_t* context_ = nullptr;
  bool connected_ = false;
  int error_ = 0;
};

// A plain TCP connection to 127.0.0.1.
class RawSocket {
 public:
  explicit RawSocket(int port);
  ~RawSocket();
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  bool connected() const { return fd_ >= 0; }
  // False if the connection fails or the bytes are not all taken within
  // `deadline` (the server does not read).
  bool send_bytes(const std::vector<std::uint8_t>& bytes,
                  std::chrono::milliseconds deadline = kDeadline);
  // Bytes that arrive within `deadline`, up to `count`.
  std::vector<std::uint8_t> receive(std::size_t count,
                                    std::chrono::milliseconds deadline = kDeadline);
  // True once the server has closed the connection (end of stream or a
  // reset), within `deadline`; answers on the way are discarded.
  bool wait_closed(std::chrono::milliseconds deadline = kDeadline);
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

// A read request (function 3 or 4) as bytes, with MBAP header.
std::vector<std::uint8_t> read_request(std::uint16_t transaction, int function, int address,
                                       int count, std::uint8_t unit = 1);

}  // namespace firetrack::app::bms::testing
