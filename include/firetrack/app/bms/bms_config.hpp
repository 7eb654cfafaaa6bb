#pragma once
// The [bms] table: the Modbus TCP status server for the building
// management system. Every key is optional; docs/modbus.md lists them.

#include <string>
#include <vector>

namespace firetrack::app::bms {

struct BmsServerConfig {
  bool enabled = false;
  std::string address = "127.0.0.1";  // an IPv4 address to listen on; "0.0.0.0": every one
  int port = 502;                     // 0 (tests only): a free port, see BmsServer::port()
  int max_clients = 8;                // one more is accepted and closed at once
  double idle_timeout_s = 60.0;       // a client sending no complete request this long is closed
  double frame_timeout_s = 2.0;       // a request begun must be complete within this
  bool commands_enabled = false;      // read-only unless true
  // IPv4 addresses or networks ("10.0.0.7", "10.0.0.0/24") allowed to
  // send commands; empty: nobody.
  std::vector<std::string> allowed_clients;
};

}  // namespace firetrack::app::bms
