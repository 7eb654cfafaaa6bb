#pragma once
// What to answer to one complete Modbus TCP request, from its bytes and the
// client's rights: a read of the map, a command, an exception, or closing a
// connection that does not speak Modbus. Pure, so that every rule of
// docs/modbus.md is tested without a socket; the server then answers through
// libmodbus. Every count and address is checked here, so that modbus_reply
// only ever takes its success path (its own error paths flush the socket
// and sleep, which the server thread must not).

#include <cstdint>
#include <span>

#include "firetrack/app/bms/status_snapshot.hpp"

namespace firetrack::app::bms {

struct ClientRights {
  bool commands_enabled = false;  // by the configuration
  bool allowed = false;           // the client's address is in allowed_clients
};

struct RequestDecision {
  enum class Action {
    reply_from_map,  // a read within the map, or an accepted command's echo
    exception,
    close,  // not Modbus: a function code of 128 or more
  };
  Action action = Action::exception;
  std::uint8_t exception_code = 0;
  // For an accepted command; or, with bad_command_value, the value refused.
  std::uint16_t command_value = 0;
  bool command = false;
  bool bad_command_value = false;
};

// `adu`: a whole frame as FrameBuffer::front gives it (MBAP header and PDU).
RequestDecision decide_request(std::span<const std::uint8_t> adu, const ClientRights& rights);

}  // namespace firetrack::app::bms
