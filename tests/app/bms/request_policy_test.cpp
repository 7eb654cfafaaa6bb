// Every rule of the map's access, on request bytes: reads within the map,
// the exception for each kind of wrong request, and commands only where
// enabled and allowed.

#include "request_policy.hpp"

#include <gtest/gtest.h>
#include <modbus/modbus.h>

#include <cstdint>
#include <vector>

#include "firetrack/app/bms/register_map.hpp"

namespace firetrack::app::bms {
namespace {

using Action = RequestDecision::Action;

const ClientRights kReadOnly{false, true};
const ClientRights kNotAllowed{true, false};
const ClientRights kMayCommand{true, true};

// An ADU: MBAP header (length from the PDU) and the PDU.
std::vector<std::uint8_t> adu(std::vector<std::uint8_t> pdu) {
  const std::size_t length = pdu.size() + 1;
  std::vector<std::uint8_t> bytes(7 + pdu.size());
  bytes[0] = 0x12;  // transaction id
  bytes[1] = 0x34;
  bytes[4] = static_cast<std::uint8_t>(length >> 8);
  bytes[5] = static_cast<std::uint8_t>(length & 0xFF);
  bytes[6] = 0x01;  // unit id
  for (std::size_t index = 0; index < pdu.size(); ++index) bytes[7 + index] = pdu[index];
  return bytes;
}

std::vector<std::uint8_t> read_request(int function, int address, int count) {
  return adu({static_cast<std::uint8_t>(function), static_cast<std::uint8_t>(address >> 8),
              static_cast<std::uint8_t>(address), static_cast<std::uint8_t>(count >> 8),
              static_cast<std::uint8_t>(count)});
}

std::vector<std::uint8_t> write_single(int address, int value) {
  return read_request(MODBUS_FC_WRITE_SINGLE_REGISTER, address, value);  // same layout
}

std::vector<std::uint8_t> write_multiple(int address, const std::vector<int>& values) {
  std::vector<std::uint8_t> pdu = {
      MODBUS_FC_WRITE_MULTIPLE_REGISTERS,       static_cast<std::uint8_t>(address >> 8),
      static_cast<std::uint8_t>(address),       0,
      static_cast<std::uint8_t>(values.size()), static_cast<std::uint8_t>(2 * values.size())};
  for (int value : values) {
    pdu.push_back(static_cast<std::uint8_t>(value >> 8));
    pdu.push_back(static_cast<std::uint8_t>(value));
  }
  return adu(pdu);
}

int exception_for(const std::vector<std::uint8_t>& request, const ClientRights& rights) {
  const RequestDecision decision = decide_request(request, rights);
  EXPECT_EQ(decision.action, Action::exception);
  return decision.exception_code;
}

TEST(RequestPolicy, ReadsWithinTheStatusBlockBothWays) {
  for (int function : {MODBUS_FC_READ_HOLDING_REGISTERS, MODBUS_FC_READ_INPUT_REGISTERS}) {
    EXPECT_EQ(decide_request(read_request(function, 0, kStatusRegisterCount), kReadOnly).action,
              Action::reply_from_map);
    EXPECT_EQ(decide_request(read_request(function, kStatusRegisterCount - 1, 1), kReadOnly).action,
              Action::reply_from_map);
  }
  EXPECT_EQ(
      decide_request(read_request(MODBUS_FC_READ_HOLDING_REGISTERS, reg::command, 1), kReadOnly)
          .action,
      Action::reply_from_map);
}

TEST(RequestPolicy, ReadsOutsideTheMapAreIllegalAddresses) {
  const int illegal_address = MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS;
  for (int function : {MODBUS_FC_READ_HOLDING_REGISTERS, MODBUS_FC_READ_INPUT_REGISTERS}) {
    EXPECT_EQ(exception_for(read_request(function, 0, kStatusRegisterCount + 1), kReadOnly),
              illegal_address);
    EXPECT_EQ(exception_for(read_request(function, kStatusRegisterCount, 1), kReadOnly),
              illegal_address);
    EXPECT_EQ(exception_for(read_request(function, 0xFFFF, 1), kReadOnly), illegal_address);
    EXPECT_EQ(exception_for(read_request(function, reg::command, 2), kReadOnly), illegal_address);
  }
  // The command register is a holding register only.
  EXPECT_EQ(exception_for(read_request(MODBUS_FC_READ_INPUT_REGISTERS, reg::command, 1), kReadOnly),
            illegal_address);
}

TEST(RequestPolicy, BadCountsAndLengthsAreIllegalValues) {
  const int illegal_value = MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
  EXPECT_EQ(exception_for(read_request(MODBUS_FC_READ_HOLDING_REGISTERS, 0, 0), kReadOnly),
            illegal_value);
  EXPECT_EQ(exception_for(read_request(MODBUS_FC_READ_INPUT_REGISTERS, 0, 126), kReadOnly),
            illegal_value);
  EXPECT_EQ(exception_for(adu({MODBUS_FC_READ_HOLDING_REGISTERS, 0, 0, 0}), kReadOnly),
            illegal_value);  // a byte short
  EXPECT_EQ(exception_for(adu({MODBUS_FC_READ_HOLDING_REGISTERS, 0, 0, 0, 1, 0}), kReadOnly),
            illegal_value);  // a byte long
  std::vector<std::uint8_t> lying = write_multiple(reg::command, {1});
  lying[7 + 5] = 4;  // byte count says two registers, one is there
  EXPECT_EQ(exception_for(lying, kMayCommand), illegal_value);
}

TEST(RequestPolicy, WritesAreIllegalFunctionsWhenReadOnlyOrNotAllowed) {
  const int illegal_function = MODBUS_EXCEPTION_ILLEGAL_FUNCTION;
  for (const ClientRights& rights : {kReadOnly, kNotAllowed, ClientRights{false, false}}) {
    EXPECT_EQ(exception_for(write_single(reg::command, 1), rights), illegal_function);
    EXPECT_EQ(exception_for(write_multiple(reg::command, {1}), rights), illegal_function);
    EXPECT_EQ(exception_for(write_single(5, 99), rights), illegal_function);  // before the address
    EXPECT_EQ(exception_for(adu({MODBUS_FC_WRITE_SINGLE_COIL, 0, 0, 0xFF, 0}), rights),
              illegal_function);
  }
}

TEST(RequestPolicy, FunctionsNotOfferedAreIllegalFunctions) {
  const int illegal_function = MODBUS_EXCEPTION_ILLEGAL_FUNCTION;
  EXPECT_EQ(exception_for(read_request(MODBUS_FC_READ_COILS, 0, 1), kMayCommand), illegal_function);
  EXPECT_EQ(exception_for(read_request(MODBUS_FC_READ_DISCRETE_INPUTS, 0, 1), kMayCommand),
            illegal_function);
  EXPECT_EQ(exception_for(adu({MODBUS_FC_WRITE_SINGLE_COIL, 0, 0, 0xFF, 0}), kMayCommand),
            illegal_function);
  EXPECT_EQ(exception_for(adu({MODBUS_FC_REPORT_SLAVE_ID}), kMayCommand), illegal_function);
  EXPECT_EQ(exception_for(adu({0x2B, 0x0E, 0x01, 0x00}), kMayCommand), illegal_function);
  EXPECT_EQ(exception_for(adu({0x00}), kMayCommand), illegal_function);
}

TEST(RequestPolicy, FunctionCodesOfExceptionsCloseTheConnection) {
  EXPECT_EQ(decide_request(adu({0x83, 0x02}), kMayCommand).action, Action::close);
  EXPECT_EQ(decide_request(adu({0xFF}), kReadOnly).action, Action::close);
}

TEST(RequestPolicy, CommandsWhereAllowed) {
  for (int code = 1; code <= 4; ++code) {
    const RequestDecision single = decide_request(write_single(reg::command, code), kMayCommand);
    EXPECT_EQ(single.action, Action::reply_from_map);
    EXPECT_TRUE(single.command);
    EXPECT_EQ(single.command_value, code);
    const RequestDecision multiple =
        decide_request(write_multiple(reg::command, {code}), kMayCommand);
    EXPECT_TRUE(multiple.command);
    EXPECT_EQ(multiple.command_value, code);
  }
}

TEST(RequestPolicy, CommandsElsewhereOrWithBadValuesAreRefused) {
  EXPECT_EQ(exception_for(write_single(0, 1), kMayCommand), MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS);
  EXPECT_EQ(exception_for(write_single(reg::command + 1, 1), kMayCommand),
            MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS);
  EXPECT_EQ(exception_for(write_multiple(reg::command, {1, 1}), kMayCommand),
            MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS);
  for (int value : {0, 7, 0xFFFF}) {
    const RequestDecision refused = decide_request(write_single(reg::command, value), kMayCommand);
    EXPECT_EQ(refused.exception_code, MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE);
    EXPECT_TRUE(refused.bad_command_value);
    EXPECT_FALSE(refused.command);
    EXPECT_EQ(refused.command_value, value);
  }
}

}  // namespace
}  // namespace firetrack::app::bms
