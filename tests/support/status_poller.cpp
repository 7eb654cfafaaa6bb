#include "status_poller.hpp"

#include <modbus/modbus.h>

#include <array>
#include <thread>

namespace firetrack::testing_support {

void poll_status_block(int port, std::chrono::nanoseconds period, const std::atomic<bool>& stop,
                       StatusPolls& polls,
                       const std::function<void(std::span<const std::uint16_t>)>& on_answer) {
  modbus_t* client = modbus_new_tcp("127.0.0.1", port);
  modbus_set_response_timeout(client, 1, 0);
  bool connected = modbus_connect(client) == 0;
  std::array<std::uint16_t, kBmsStatusRegisters> registers{};
  auto next = std::chrono::steady_clock::now();
  while (!stop.load()) {
    next += period;
    std::this_thread::sleep_until(next);
    polls.requests.fetch_add(1);
    if (!connected) connected = modbus_connect(client) == 0;
    if (connected && modbus_read_input_registers(client, 0, kBmsStatusRegisters,
                                                 registers.data()) == kBmsStatusRegisters) {
      polls.answered.fetch_add(1);
      if (on_answer) on_answer(registers);
    } else {
      polls.failed.fetch_add(1);
      modbus_close(client);
      connected = false;
    }
  }
  modbus_close(client);
  modbus_free(client);
}

}  // namespace firetrack::testing_support
