#pragma once
// The Modbus TCP status server for the building management system. It runs
// its own thread: it answers reads from the latest snapshot the control loop
// published and hands accepted commands to BmsCommands, so that nothing it
// does (a slow client, a flood, garbage) can hold up the control thread.
// docs/modbus.md describes the map and every rule.

#include <cstdint>
#include <memory>

#include "firetrack/app/bms/bms_commands.hpp"
#include "firetrack/app/bms/bms_config.hpp"
#include "firetrack/app/bms/status_publisher.hpp"

namespace firetrack::app::bms {

// What the server has done since it started, for diagnostics and tests.
struct BmsServerCounters {
  int clients_connected = 0;
  std::uint64_t connections_accepted = 0;
  std::uint64_t connections_refused = 0;  // beyond max_clients
  std::uint64_t requests_answered = 0;    // replies and exceptions sent
  std::uint64_t exceptions_sent = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t closed_malformed = 0;    // not Modbus TCP
  std::uint64_t closed_idle = 0;         // idle_timeout_s without a complete request
  std::uint64_t closed_incomplete = 0;   // a request not completed within frame_timeout_s
  std::uint64_t closed_send_failed = 0;  // an answer could not be sent (the client does not read)
};

class BmsServer {
 public:
  // Throws std::invalid_argument for a configuration that cannot work (an
  // address or allowed client that is not IPv4), which read_bms_section
  // already rejects. `status` and `commands` must outlive the server.
  BmsServer(BmsServerConfig config, const StatusPublisher& status, BmsCommands& commands);
  ~BmsServer();  // stops
  BmsServer(const BmsServer&) = delete;
  BmsServer& operator=(const BmsServer&) = delete;

  // Listens and starts the thread. Throws std::runtime_error naming the
  // address, the port and the reason when it cannot listen (e.g. the port is
  // in use). Once only.
  void start();
  // Ends the thread and closes every connection; returns as soon as the
  // thread has seen the wake-up (no poll timeout to wait out). Idempotent.
  void stop();

  bool running() const;
  int port() const;  // the port listened on (the kernel's choice for port 0)
  BmsServerCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace firetrack::app::bms
