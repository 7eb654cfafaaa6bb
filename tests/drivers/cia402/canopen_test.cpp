// The CANopen and CiA 402 building blocks on their own: frames, codes to
// text, statusword decoding and the next power transition.

#include "firetrack/drivers/cia402/canopen.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include "firetrack/drivers/cia402/power_state.hpp"
#include "firetrack/drivers/cia402/sdo_client.hpp"

namespace {

using namespace firetrack::drivers;
using cia402::PowerState;
using testing::HasSubstr;

can_frame frame_with(canid_t id, std::initializer_list<std::uint8_t> bytes) {
  can_frame frame{};
  frame.can_id = id;
  frame.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t at = 0;
  for (std::uint8_t byte : bytes) frame.data[at++] = byte;
  return frame;
}

TEST(Cia402CanopenFrames, CobIdsFollowThePredefinedConnectionSet) {
  EXPECT_EQ(canopen::emcy_cob_id(3), 0x083u);
  EXPECT_EQ(canopen::tpdo1_cob_id(3), 0x183u);
  EXPECT_EQ(canopen::rpdo1_cob_id(3), 0x203u);
  EXPECT_EQ(canopen::sdo_response_cob_id(3), 0x583u);
  EXPECT_EQ(canopen::sdo_request_cob_id(3), 0x603u);
  EXPECT_EQ(canopen::heartbeat_cob_id(3), 0x703u);
}

TEST(Cia402CanopenFrames, MasterFiltersPassOnlyTheNodesFramesToTheMaster) {
  const auto filters = canopen::master_filters(5);
  ASSERT_EQ(filters.size(), 4u);
  auto passes = [&](canid_t id) {
    for (const can_filter& filter : filters) {
      if ((id & filter.can_mask) == (filter.can_id & filter.can_mask)) return true;
    }
    return false;
  };
  EXPECT_TRUE(passes(0x705));
  EXPECT_TRUE(passes(0x085));
  EXPECT_TRUE(passes(0x585));
  EXPECT_TRUE(passes(0x185));
  EXPECT_FALSE(passes(0x706));  // another node's heartbeat
  EXPECT_FALSE(passes(0x605));  // our own SDO requests
  EXPECT_FALSE(passes(0x185 | CAN_EFF_FLAG));
  EXPECT_FALSE(passes(0x185 | CAN_RTR_FLAG));
}

TEST(Cia402CanopenFrames, NmtFrameCarriesCommandAndNode) {
  const can_frame start = canopen::nmt_frame(canopen::NmtCommand::start, 7);
  EXPECT_EQ(start.can_id, 0x000u);
  ASSERT_EQ(start.len, 2);
  EXPECT_EQ(start.data[0], 0x01);
  EXPECT_EQ(start.data[1], 7);
  EXPECT_EQ(canopen::nmt_frame(canopen::NmtCommand::reset_node, 7).data[0], 0x81);
  EXPECT_EQ(canopen::nmt_frame(canopen::NmtCommand::enter_pre_operational, 7).data[0], 0x80);
}

TEST(Cia402CanopenFrames, HeartbeatDecodesStatesAndRejectsGarbage) {
  EXPECT_EQ(canopen::decode_heartbeat(frame_with(0x703, {0x05})), canopen::NmtState::operational);
  EXPECT_EQ(canopen::decode_heartbeat(frame_with(0x703, {0x7F})),
            canopen::NmtState::pre_operational);
  EXPECT_EQ(canopen::decode_heartbeat(frame_with(0x703, {0x00})), canopen::NmtState::boot_up);
  EXPECT_FALSE(canopen::decode_heartbeat(frame_with(0x703, {0x05, 0x00})));
  EXPECT_FALSE(canopen::decode_heartbeat(frame_with(0x703, {})));
  EXPECT_FALSE(canopen::decode_heartbeat(frame_with(0x703, {0x42})));
}

TEST(Cia402CanopenFrames, EmergencyDecodesCodeRegisterAndManufacturerBytes) {
  const auto emergency =
      canopen::decode_emergency(frame_with(0x083, {0x10, 0x23, 0x03, 1, 2, 3, 4, 0xAB}));
  ASSERT_TRUE(emergency);
  EXPECT_EQ(emergency->error_code, 0x2310);
  EXPECT_EQ(emergency->error_register, 0x03);
  EXPECT_EQ(emergency->manufacturer[4], 0xAB);
  const std::string text = canopen::describe(*emergency);
  EXPECT_THAT(text, HasSubstr("0x2310"));
  EXPECT_THAT(text, HasSubstr("continuous over-current"));
  EXPECT_THAT(text, HasSubstr("generic, current"));
  EXPECT_THAT(text, HasSubstr("01 02 03 04 AB"));
  EXPECT_FALSE(canopen::decode_emergency(frame_with(0x083, {0x10, 0x23, 0x03})));
}

TEST(Cia402CanopenFrames, EmergencyCodesFallBackToTheirGroupAndClass) {
  EXPECT_EQ(canopen::emergency_code_text(0x8611), "following error");
  EXPECT_EQ(canopen::emergency_code_text(0x3211), "voltage inside the device");
  EXPECT_EQ(canopen::emergency_code_text(0x5123), "device hardware");
  EXPECT_EQ(canopen::emergency_code_text(0xFF42), "device specific");
  EXPECT_EQ(canopen::emergency_code_text(0x0042), "unknown error code");
}

TEST(Cia402CanopenFrames, EmergencyFrameRoundTrips) {
  const canopen::Emergency sent{0x8130, 0x11, {9, 8, 7, 6, 5}};
  const auto received = canopen::decode_emergency(canopen::emergency_frame(4, sent));
  ASSERT_TRUE(received);
  EXPECT_EQ(received->error_code, sent.error_code);
  EXPECT_EQ(received->error_register, sent.error_register);
  EXPECT_EQ(received->manufacturer, sent.manufacturer);
}

TEST(Cia402CanopenFrames, ErrorFramesTellBusOffErrorPassiveAndRecovery) {
  can_frame bus_off{};
  bus_off.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  bus_off.len = CAN_ERR_DLC;
  auto report = canopen::decode_error_frame(bus_off);
  ASSERT_TRUE(report);
  EXPECT_TRUE(report->bus_off);
  EXPECT_THAT(report->description, HasSubstr("bus-off"));

  can_frame passive{};
  passive.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  passive.len = CAN_ERR_DLC;
  passive.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  report = canopen::decode_error_frame(passive);
  ASSERT_TRUE(report);
  EXPECT_TRUE(report->error_passive);
  EXPECT_FALSE(report->bus_off);
  EXPECT_THAT(report->description, HasSubstr("error-passive (transmit errors)"));

  can_frame restarted{};
  restarted.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  restarted.len = CAN_ERR_DLC;
  report = canopen::decode_error_frame(restarted);
  ASSERT_TRUE(report);
  EXPECT_TRUE(report->recovered);

  EXPECT_FALSE(canopen::decode_error_frame(frame_with(0x183, {1, 2})));
}

TEST(Cia402SdoAbortCodes, StandardCodesHaveTheirText) {
  EXPECT_EQ(canopen::sdo_abort_text(0x06020000), "object does not exist in the object dictionary");
  EXPECT_EQ(canopen::sdo_abort_text(0x05030000), "toggle bit not alternated");
  EXPECT_EQ(canopen::sdo_abort_text(0x06090030), "invalid value for parameter");
  EXPECT_EQ(canopen::sdo_abort_text(0x08000022),
            "data cannot be transferred or stored in the present device state");
  EXPECT_EQ(canopen::sdo_abort_text(0x12345678), "unknown abort code");
}

TEST(Cia402PowerState, StatuswordMasksIgnoreTheOtherBits) {
  EXPECT_EQ(cia402::decode_power_state(0x0000), PowerState::not_ready_to_switch_on);
  EXPECT_EQ(cia402::decode_power_state(0x0040), PowerState::switch_on_disabled);
  // Bit 5 (quick stop) is meaningless in switch on disabled.
  EXPECT_EQ(cia402::decode_power_state(0x0060), PowerState::switch_on_disabled);
  EXPECT_EQ(cia402::decode_power_state(0x0231), PowerState::ready_to_switch_on);
  EXPECT_EQ(cia402::decode_power_state(0x0233), PowerState::switched_on);
  EXPECT_EQ(cia402::decode_power_state(0x1637), PowerState::operation_enabled);
  EXPECT_EQ(cia402::decode_power_state(0x0007), PowerState::quick_stop_active);
  EXPECT_EQ(cia402::decode_power_state(0x001F), PowerState::fault_reaction_active);
  EXPECT_EQ(cia402::decode_power_state(0x0218), PowerState::fault);
  EXPECT_EQ(cia402::decode_power_state(0x0029), PowerState::unknown);
  EXPECT_EQ(cia402::power_state_name(PowerState::operation_enabled), "operation enabled");
}

TEST(Cia402PowerState, EnablingTakesOneTransitionAtATime) {
  PowerState state = PowerState::not_ready_to_switch_on;
  std::vector<std::uint16_t> controlwords;
  for (int steps = 0; steps < 10; ++steps) {
    const auto step = cia402::next_power_step(state, true);
    if (!step) break;
    controlwords.push_back(step->controlword);
    state = step->expected;
  }
  EXPECT_EQ(state, PowerState::operation_enabled);
  EXPECT_EQ(controlwords, (std::vector<std::uint16_t>{0x0000, 0x0006, 0x0007, 0x000F}));
}

TEST(Cia402PowerState, DisablingEndsInReadyToSwitchOn) {
  auto step = cia402::next_power_step(PowerState::operation_enabled, false);
  ASSERT_TRUE(step);
  EXPECT_EQ(step->controlword, cia402::controlword::kShutdown);
  EXPECT_EQ(step->expected, PowerState::ready_to_switch_on);
  EXPECT_FALSE(cia402::next_power_step(PowerState::ready_to_switch_on, false));
  step = cia402::next_power_step(PowerState::quick_stop_active, true);
  ASSERT_TRUE(step);
  EXPECT_EQ(step->expected, PowerState::switch_on_disabled);
  // Only a fault reset leaves the fault state.
  EXPECT_FALSE(cia402::next_power_step(PowerState::fault, true));
  EXPECT_FALSE(cia402::next_power_step(PowerState::unknown, true));
}

}  // namespace
