#include "request_policy.hpp"

#include <modbus/modbus.h>

#include "firetrack/app/bms/register_map.hpp"
#include "frame_buffer.hpp"

namespace firetrack::app::bms {
namespace {

using Action = RequestDecision::Action;

RequestDecision exception(int code) {
  RequestDecision decision;
  decision.action = Action::exception;
  decision.exception_code = static_cast<std::uint8_t>(code);
  return decision;
}

RequestDecision reply() {
  RequestDecision decision;
  decision.action = Action::reply_from_map;
  return decision;
}

int word_at(std::span<const std::uint8_t> pdu, std::size_t offset) {
  return (pdu[offset] << 8) | pdu[offset + 1];
}

bool inside_status(int address, int count) {
  return address >= 0 && address + count <= kStatusRegisterCount;
}

bool valid_command(int value) {
  return value >= static_cast<int>(CommandCode::reset_fault) &&
         value <= static_cast<int>(kLastCommandCode);
}

RequestDecision decide_read(std::span<const std::uint8_t> pdu, bool holding) {
  if (pdu.size() != 5) return exception(MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE);
  const int address = word_at(pdu, 1);
  const int count = word_at(pdu, 3);
  if (count < 1 || count > MODBUS_MAX_READ_REGISTERS) {
    return exception(MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE);
  }
  const bool command_register = holding && address == reg::command && count == 1;
  if (!inside_status(address, count) && !command_register) {
    return exception(MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS);
  }
  return reply();
}

RequestDecision decide_command(int address, int count, int value) {
  if (address != reg::command || count != 1) {
    return exception(MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS);
  }
  if (!valid_command(value)) {
    RequestDecision refused = exception(MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE);
    refused.bad_command_value = true;
    refused.command_value = static_cast<std::uint16_t>(value);
    return refused;
  }
  RequestDecision accepted = reply();
  accepted.command = true;
  accepted.command_value = static_cast<std::uint16_t>(value);
  return accepted;
}

bool is_write(int function) {
  switch (function) {
    case MODBUS_FC_WRITE_SINGLE_COIL:
    case MODBUS_FC_WRITE_SINGLE_REGISTER:
    case MODBUS_FC_WRITE_MULTIPLE_COILS:
    case MODBUS_FC_WRITE_MULTIPLE_REGISTERS:
    case MODBUS_FC_MASK_WRITE_REGISTER:
    case MODBUS_FC_WRITE_AND_READ_REGISTERS:
      return true;
    default:
      return false;
  }
}

}  // namespace

RequestDecision decide_request(std::span<const std::uint8_t> adu, const ClientRights& rights) {
  const std::span<const std::uint8_t> pdu = adu.subspan(kMbapHeaderBytes);
  const int function = pdu[0];
  if (function >= 0x80) {
    RequestDecision close;
    close.action = Action::close;
    return close;
  }
  if (function == MODBUS_FC_READ_HOLDING_REGISTERS) return decide_read(pdu, true);
  if (function == MODBUS_FC_READ_INPUT_REGISTERS) return decide_read(pdu, false);
  if (!is_write(function)) return exception(MODBUS_EXCEPTION_ILLEGAL_FUNCTION);
  // To a client that may not command, the server is read-only: writing is
  // not a function it offers.
  if (!rights.commands_enabled || !rights.allowed) {
    return exception(MODBUS_EXCEPTION_ILLEGAL_FUNCTION);
  }
  if (function == MODBUS_FC_WRITE_SINGLE_REGISTER) {
    if (pdu.size() != 5) return exception(MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE);
    return decide_command(word_at(pdu, 1), 1, word_at(pdu, 3));
  }
  if (function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS) {
    if (pdu.size() < 6) return exception(MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE);
    const int count = word_at(pdu, 3);
    const std::size_t byte_count = pdu[5];
    if (count < 1 || count > MODBUS_MAX_WRITE_REGISTERS ||
        byte_count != 2 * static_cast<std::size_t>(count) || pdu.size() != 6 + byte_count) {
      return exception(MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE);
    }
    return decide_command(word_at(pdu, 1), count, word_at(pdu, 6));
  }
  // Coils, mask write, write-and-read: there is nothing of the kind here.
  return exception(MODBUS_EXCEPTION_ILLEGAL_FUNCTION);
}

}  // namespace firetrack::app::bms
