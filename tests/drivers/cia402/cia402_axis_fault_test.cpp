// The axis when things go wrong: drive faults with and without EMCY and
// their reset, a missed heartbeat, silence, SDO aborts and timeouts in the
// set-up, bus-off and error-passive, garbage on the bus, transitions and
// handshakes that time out, a drive that restarts, a vanished peer.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include "axis_fixture.hpp"

namespace firetrack::drivers::cia402_sim {
namespace {

using cia402::PowerState;
using ::testing::AnyOf;
using ::testing::HasSubstr;

TEST_F(Cia402AxisTest, DriveFaultIsDecodedAndResetOnARisingEdge) {
  Cia402AxisConfig config = test_axis_config();
  config.state_transition_timeout_ms = 400;
  start({}, config);
  enable();
  drive->inject_fault(0x2310, 0x03, {1, 2, 3, 4, 5});
  ASSERT_TRUE(wait_fault(hal::AxisFault::drive_fault));
  hal::AxisStatus status = axis->status();
  EXPECT_THAT(status.fault_detail, HasSubstr("EMCY 0x2310 (continuous over-current)"));
  EXPECT_THAT(status.fault_detail, HasSubstr("error register 0x03 (generic, current)"));
  EXPECT_THAT(status.fault_detail, HasSubstr("manufacturer data 01 02 03 04 05"));
  EXPECT_FALSE(status.enabled);
  EXPECT_FALSE(status.settled);
  EXPECT_THAT(axis->diagnostics().last_emergency, HasSubstr("0x2310"));

  // The cause is still there: the reset does not clear it (bit 7 stays up
  // its timeout, skipped over).
  axis->reset_fault();
  ASSERT_TRUE(wait_controlword(0x0080));
  clock.skip(std::chrono::milliseconds(450));
  ASSERT_TRUE(wait_detail("the fault reset did not clear it"));
  EXPECT_EQ(axis->status().fault, hal::AxisFault::drive_fault);
  EXPECT_EQ(drive->state().fault_resets, 0);

  drive->clear_fault_cause();
  axis->reset_fault();
  ASSERT_TRUE(wait_for([&] {
    const auto now = axis->status();
    return now.fault == hal::AxisFault::none && now.enabled;
  })) << axis->status().fault_detail;
  EXPECT_EQ(drive->state().fault_resets, 1);
  // Bit 7 low, then high: the edge the drive acts on.
  EXPECT_TRUE(in_order(drive->state().controlwords, {0x0000, 0x0080, 0x0000, 0x0080}));
  const double from = axis->status().position_deg;
  axis->move_to(from + 2.0, 45.0);
  EXPECT_TRUE(wait_settled_at(from + 2.0));
}

TEST_F(Cia402AxisTest, FaultWithoutEmcyIsExplainedFromTheErrorCodeObject) {
  start();
  enable();
  drive->inject_fault(0x7305, 0x01, {}, false);
  ASSERT_TRUE(wait_fault(hal::AxisFault::drive_fault));
  ASSERT_TRUE(wait_detail("from 0x603F")) << axis->status().fault_detail;
  EXPECT_THAT(axis->status().fault_detail,
              HasSubstr("error code 0x7305 (incremental encoder 1 fault)"));
}

TEST_F(Cia402AxisTest, MissedHeartbeatIsCommunicationLostAndResetSetsUpAgain) {
  start();
  enable();
  const int writes_before = drive->state().profile_velocity_writes;
  drive->stop_heartbeat(true);
  wait_caught_up();
  clock.skip(std::chrono::milliseconds(1050));  // past the 1 s heartbeat timeout
  ASSERT_TRUE(wait_fault(hal::AxisFault::communication_lost));
  EXPECT_THAT(axis->status().fault_detail, HasSubstr("no heartbeat from node 3"));
  // The joint is halted, still powered.
  EXPECT_TRUE(wait_for([&] { return (drive->state().controlwords.back() & 0x0100) != 0; }));
  drive->stop_heartbeat(false);
  axis->reset_fault();
  ASSERT_TRUE(wait_for([&] {
    const auto status = axis->status();
    return status.fault == hal::AxisFault::none && status.enabled;
  })) << axis->status().fault_detail;
  EXPECT_GT(drive->state().profile_velocity_writes, writes_before);  // the set-up ran again
  axis->move_to(1.0, 45.0);
  EXPECT_TRUE(wait_settled_at(1.0));
}

TEST_F(Cia402AxisTest, SilentDriveIsCommunicationLost) {
  start();
  enable();
  drive->set_silent(true);
  wait_caught_up();
  clock.skip(std::chrono::milliseconds(1050));
  ASSERT_TRUE(wait_fault(hal::AxisFault::communication_lost));
  EXPECT_THAT(axis->status().fault_detail,
              AnyOf(HasSubstr("no heartbeat from node 3"), HasSubstr("no TPDO1 from node 3")));
  EXPECT_FALSE(axis->status().settled);
}

TEST_F(Cia402AxisTest, SdoAbortDuringSetUpIsDecoded) {
  start({}, test_axis_config(), [](SimDrive& drive) { drive.abort_sdo_on(0x6060, 0x06090030); });
  ASSERT_TRUE(wait_fault(hal::AxisFault::drive_fault));
  const std::string detail = axis->status().fault_detail;
  EXPECT_THAT(detail, HasSubstr("set-up of node 3: writing mode of operation 0x6060:00 = 1"));
  EXPECT_THAT(detail, HasSubstr("0x06090030 (invalid value for parameter)"));
  EXPECT_FALSE(axis->diagnostics().set_up);
}

TEST_F(Cia402AxisTest, SdoTimeoutDuringSetUpIsAClearErrorAndResetRetries) {
  Cia402AxisConfig config = test_axis_config();
  config.sdo_timeout_ms = 100;
  start({}, config, [](SimDrive& drive) { drive.set_silent(true); });
  ASSERT_TRUE(wait_fault(hal::AxisFault::communication_lost));
  const std::string detail = axis->status().fault_detail;
  EXPECT_THAT(detail, HasSubstr("set-up of node 3: reading device type 0x1000:00"));
  EXPECT_THAT(detail, HasSubstr("no answer within 100 ms"));
  drive->set_silent(false);
  axis->reset_fault();
  enable();
  EXPECT_EQ(axis->status().fault, hal::AxisFault::none);
  EXPECT_TRUE(axis->diagnostics().set_up);
}

TEST_F(Cia402AxisTest, BusOffIsCommunicationLost) {
  start();
  enable();
  drive->send_error_frame(CAN_ERR_BUSOFF, 0);
  ASSERT_TRUE(wait_fault(hal::AxisFault::communication_lost));
  EXPECT_THAT(axis->status().fault_detail, HasSubstr("CAN bus-off on sim"));
  axis->reset_fault();
  EXPECT_TRUE(wait_for([&] {
    const auto status = axis->status();
    return status.fault == hal::AxisFault::none && status.enabled;
  }));
}

TEST_F(Cia402AxisTest, ErrorPassiveIsCommunicationLostButRecoveryIsNot) {
  start();
  enable();
  drive->send_error_frame(CAN_ERR_RESTARTED, 0);
  drive->send_error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE);
  axis->move_to(1.0, 45.0);
  ASSERT_TRUE(wait_settled_at(1.0));
  EXPECT_EQ(axis->status().fault, hal::AxisFault::none);
  drive->send_error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  ASSERT_TRUE(wait_fault(hal::AxisFault::communication_lost));
  EXPECT_THAT(axis->status().fault_detail, HasSubstr("error-passive (receive errors)"));
}

TEST_F(Cia402AxisTest, MalformedFramesAreCountedAndNeverStopTheAxis) {
  start();
  enable();
  auto frame = [](canid_t id, std::uint8_t len, std::uint8_t fill) {
    can_frame made{};
    made.can_id = id;
    made.len = len;
    for (auto& byte : made.data) byte = fill;
    return made;
  };
  drive->send_frame(frame(0x183, 3, 0x08));   // TPDO1 too short
  drive->send_frame(frame(0x703, 2, 0x05));   // heartbeat too long
  drive->send_frame(frame(0x703, 1, 0x42));   // no such NMT state
  drive->send_frame(frame(0x083, 4, 0x10));   // EMCY too short
  drive->send_frame(frame(0x183, 15, 0x08));  // DLC beyond 8
  const char five_bytes[5] = {1, 2, 3, 4, 5};
  drive->send_raw(five_bytes, sizeof five_bytes);           // not a CAN frame at all
  drive->send_frame(frame(0x183 | CAN_EFF_FLAG, 6, 0x08));  // 29-bit: not ours
  drive->send_frame(frame(0x183 | CAN_RTR_FLAG, 0, 0));     // remote request
  drive->send_frame(frame(0x184, 6, 0x08));                 // another node's TPDO1
  drive->send_frame(frame(0x583, 8, 0x43));                 // an SDO answer nobody asked for
  ASSERT_TRUE(wait_for([&] { return axis->diagnostics().malformed_frames >= 6; }));
  axis->move_to(2.0, 45.0);
  ASSERT_TRUE(wait_settled_at(2.0));
  EXPECT_EQ(axis->status().fault, hal::AxisFault::none) << axis->status().fault_detail;
  EXPECT_TRUE(axis->status().enabled);
}

TEST_F(Cia402AxisTest, TransitionThatTimesOutIsADriveFault) {
  Cia402AxisConfig config = test_axis_config();
  config.state_transition_timeout_ms = 300;
  start({}, config, [](SimDrive& drive) { drive.refuse_operation(true); });
  axis->enable();
  ASSERT_TRUE(wait_controlword(0x000F));  // "enable operation", not obeyed
  clock.skip(std::chrono::milliseconds(350));
  ASSERT_TRUE(wait_fault(hal::AxisFault::drive_fault));
  const std::string detail = axis->status().fault_detail;
  EXPECT_THAT(detail,
              HasSubstr("did not reach 'operation enabled' within 300 ms of 'enable operation'"));
  EXPECT_THAT(detail, HasSubstr("no main voltage"));
  EXPECT_FALSE(axis->status().enabled);
  // Left with its power stage off.
  EXPECT_TRUE(
      wait_for([&] { return drive->state().power_state == PowerState::ready_to_switch_on; }));
  drive->refuse_operation(false);
  axis->reset_fault();
  enable();
  EXPECT_EQ(axis->status().fault, hal::AxisFault::none);
}

TEST_F(Cia402AxisTest, SetpointNotAcknowledgedIsADriveFault) {
  Cia402AxisConfig config = test_axis_config();
  config.state_transition_timeout_ms = 300;
  start({}, config);
  enable();
  drive->ignore_setpoints(true);
  axis->move_to(5.0, 45.0);
  ASSERT_TRUE(wait_controlword(0x003F));  // enabled, new set-point, change set immediately
  clock.skip(std::chrono::milliseconds(350));
  ASSERT_TRUE(wait_fault(hal::AxisFault::drive_fault));
  EXPECT_THAT(axis->status().fault_detail,
              HasSubstr("did not acknowledge a new set-point within 300 ms"));
  EXPECT_TRUE(wait_for([&] { return (drive->state().controlwords.back() & 0x0100) != 0; }));
  drive->ignore_setpoints(false);
  axis->reset_fault();
  ASSERT_TRUE(wait_for([&] { return axis->status().fault == hal::AxisFault::none; }));
  axis->move_to(5.0, 45.0);
  EXPECT_TRUE(wait_settled_at(5.0));
}

TEST_F(Cia402AxisTest, QuickStopByTheDriveIsAFaultNotAnAutomaticRestart) {
  start();
  enable();
  drive->quick_stop();
  ASSERT_TRUE(wait_fault(hal::AxisFault::drive_fault));
  EXPECT_THAT(axis->status().fault_detail,
              HasSubstr("left 'operation enabled' on its own, now 'quick stop active'"));
  // Brought down to a safe state, not back up.
  ASSERT_TRUE(
      wait_for([&] { return drive->state().power_state == PowerState::ready_to_switch_on; }));
  EXPECT_FALSE(axis->status().enabled);
  axis->reset_fault();
  enable();
  EXPECT_EQ(axis->status().fault, hal::AxisFault::none);
}

TEST_F(Cia402AxisTest, DriveRestartIsDetectedAndResetSetsItUpAgain) {
  start();
  enable();
  drive->reboot();
  ASSERT_TRUE(wait_fault(hal::AxisFault::communication_lost));
  EXPECT_THAT(axis->status().fault_detail, HasSubstr("node 3 restarted (boot-up message)"));
  EXPECT_EQ(drive->object<std::uint8_t>(0x1600, 0), 1);  // its defaults are back
  axis->reset_fault();
  enable();
  EXPECT_EQ(drive->object<std::uint8_t>(0x1600, 0), 2);
  axis->move_to(1.0, 45.0);
  EXPECT_TRUE(wait_settled_at(1.0));
}

TEST_F(Cia402AxisTest, VanishedPeerIsCommunicationLost) {
  start();
  enable();
  drive.reset();  // closes its end of the socketpair
  ASSERT_TRUE(wait_fault(hal::AxisFault::communication_lost));
  EXPECT_THAT(axis->status().fault_detail, HasSubstr("closed by its peer"));
  EXPECT_FALSE(axis->status().enabled);
}

}  // namespace
}  // namespace firetrack::drivers::cia402_sim
