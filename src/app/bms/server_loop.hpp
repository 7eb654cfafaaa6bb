#pragma once
// The BMS server's thread: one poll() over a wake-up eventfd, the listening
// socket and every client; each client's bytes framed by FrameBuffer, each
// request decided by decide_request and answered through libmodbus
// (modbus_set_socket + modbus_reply / modbus_reply_exception on one server
// context, as libmodbus's own multi-client example does). Every socket is
// non-blocking, so that no client can stall the others.

#include <modbus/modbus.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firetrack/app/bms/bms_commands.hpp"
#include "firetrack/app/bms/bms_config.hpp"
#include "firetrack/app/bms/bms_server.hpp"
#include "firetrack/app/bms/ipv4_network.hpp"
#include "firetrack/app/bms/status_publisher.hpp"
#include "firetrack/common/log_throttle.hpp"
#include "frame_buffer.hpp"

namespace firetrack::app::bms {

class ServerLoop {
 public:
  // Takes `context` (from modbus_new_tcp) and `listen_fd` (from
  // modbus_tcp_listen). Throws std::runtime_error if it cannot make its
  // eventfd or register map.
  ServerLoop(const BmsServerConfig& config, std::vector<Ipv4Network> allowed,
             const StatusPublisher& status, BmsCommands& commands, modbus_t* context,
             int listen_fd);
  ~ServerLoop();  // closes every socket
  ServerLoop(const ServerLoop&) = delete;
  ServerLoop& operator=(const ServerLoop&) = delete;

  void run();   // until wake()
  void wake();  // from any thread
  BmsServerCounters counters() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Client;
  struct Counters {
    std::atomic<int> clients_connected{0};
    std::atomic<std::uint64_t> connections_accepted{0};
    std::atomic<std::uint64_t> connections_refused{0};
    std::atomic<std::uint64_t> requests_answered{0};
    std::atomic<std::uint64_t> exceptions_sent{0};
    std::atomic<std::uint64_t> commands_accepted{0};
    std::atomic<std::uint64_t> closed_malformed{0};
    std::atomic<std::uint64_t> closed_idle{0};
    std::atomic<std::uint64_t> closed_incomplete{0};
    std::atomic<std::uint64_t> closed_send_failed{0};
  };

  void accept_clients(Clock::time_point now);
  void serve(Client& client, Clock::time_point now);
  void answer(Client& client, std::span<const std::uint8_t> frame, Clock::time_point now);
  void expire(Clock::time_point now);
  // `counter`: the reason's count (none for a client leaving by itself).
  void close_client(Client& client, std::atomic<std::uint64_t>* counter, const char* reason,
                    bool abortive = false);
  void refresh_registers();
  int poll_timeout_ms(Clock::time_point now) const;

  const BmsServerConfig config_;
  const std::vector<Ipv4Network> allowed_;
  const StatusPublisher& status_;
  BmsCommands& commands_;
  modbus_t* context_;
  modbus_mapping_t* mapping_ = nullptr;
  int listen_fd_;
  int wake_fd_ = -1;
  std::atomic<bool> stop_requested_{false};
  std::vector<std::unique_ptr<Client>> clients_;
  std::optional<Clock::time_point> accept_paused_until_;  // out of file descriptors

  // The last command an allowed client wrote, for the map.
  CommandCode last_command_ = CommandCode::none;
  CommandResult last_result_ = CommandResult::none;
  std::uint64_t last_sequence_ = 0;
  std::uint16_t accepted_commands_ = 0;

  Counters counters_;
  LogThrottle refused_log_{std::chrono::seconds(10)};
  LogThrottle closed_log_{std::chrono::seconds(10)};
  LogThrottle command_log_{std::chrono::seconds(1)};
};

}  // namespace firetrack::app::bms
