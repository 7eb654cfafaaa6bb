// The axis against the simulated drive: set-up, the power state machine,
// moves in degrees, the set-point handshake, halt, disable and the shutdown
// at the end.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "axis_fixture.hpp"
#include "firetrack/hal/monotonic_clock.hpp"

namespace firetrack::drivers::cia402_sim {
namespace {

using cia402::PowerState;
using ::testing::HasSubstr;

TEST_F(Cia402AxisTest, SetUpMapsThePdosAndWritesTheProfile) {
  SimDriveOptions options;
  options.start_position_counts = 12345;
  start(options);
  ASSERT_TRUE(wait_for([&] { return axis->diagnostics().set_up; }))
      << axis->diagnostics().setup_error;
  const Cia402Diagnostics diagnostics = axis->diagnostics();
  EXPECT_EQ(diagnostics.device_name, "firetrack simulated CiA 402 servo drive");  // segmented
  EXPECT_EQ(diagnostics.device_type, 0x00020192u);
  EXPECT_EQ(drive->object<std::uint8_t>(0x1600, 0), 2);
  EXPECT_EQ(drive->object<std::uint32_t>(0x1600, 1), 0x60400010u);
  EXPECT_EQ(drive->object<std::uint32_t>(0x1600, 2), 0x607A0020u);
  EXPECT_EQ(drive->object<std::uint8_t>(0x1A00, 0), 2);
  EXPECT_EQ(drive->object<std::uint32_t>(0x1A00, 1), 0x60410010u);
  EXPECT_EQ(drive->object<std::uint32_t>(0x1A00, 2), 0x60640020u);
  EXPECT_EQ(drive->object<std::uint32_t>(0x1400, 1), 0x203u);
  EXPECT_EQ(drive->object<std::uint32_t>(0x1800, 1), 0x183u);
  EXPECT_EQ(drive->object<std::uint16_t>(0x1800, 3), 10);  // 1 ms in 100 us
  EXPECT_EQ(drive->object<std::uint16_t>(0x1800, 5), 20);
  EXPECT_EQ(drive->object<std::uint16_t>(0x1017, 0), 50);
  EXPECT_EQ(drive->object<std::int8_t>(0x6061, 0), 1);
  EXPECT_EQ(drive->object<std::uint32_t>(0x6081, 0), 90000u);
  EXPECT_EQ(drive->object<std::uint32_t>(0x6083, 0), 900000u);
  EXPECT_EQ(drive->object<std::uint32_t>(0x6084, 0), 900000u);
  EXPECT_EQ(drive->object<std::uint32_t>(0x6085, 0), 1800000u);
  EXPECT_EQ(drive->object<std::uint32_t>(0x6067, 0), 20u);
  EXPECT_TRUE(wait_for([&] { return drive->state().nmt_state == canopen::NmtState::operational; }));
  EXPECT_TRUE(wait_for([&] { return std::abs(axis->status().position_deg - 12.345) < 1e-9; }));
  const hal::AxisStatus status = axis->status();
  EXPECT_FALSE(status.enabled);
  EXPECT_EQ(status.fault, hal::AxisFault::none) << status.fault_detail;
}

TEST_F(Cia402AxisTest, EnableStepsThroughThePowerStatesOneAtATime) {
  start();
  enable();
  EXPECT_EQ(drive->state().power_state, PowerState::operation_enabled);
  // The last RPDO may still be on its way when the status says enabled.
  EXPECT_TRUE(wait_for([&] {
    return in_order(drive->state().controlwords, {0x0006, 0x0007, 0x000F, 0x002F});
  }));
  EXPECT_EQ(axis->diagnostics().power_state, "operation enabled");
}

TEST_F(Cia402AxisTest, MoveReachesItsTargetInDegrees) {
  SimDriveOptions options;
  options.start_position_counts = 5000;
  start(options);
  enable();
  EXPECT_NEAR(axis->status().position_deg, 5.0, 1e-9);
  axis->move_to(30.0, 45.0);
  // Taken at once, not settled until the drive has done it.
  EXPECT_FALSE(axis->status().settled);
  EXPECT_DOUBLE_EQ(axis->status().target_deg, 30.0);
  EXPECT_TRUE(wait_for([&] { return axis->status().velocity_dps > 20.0; }));
  ASSERT_TRUE(wait_settled_at(30.0)) << axis->status().position_deg;
  const hal::AxisStatus status = axis->status();
  EXPECT_DOUBLE_EQ(status.target_deg, 30.0);
  EXPECT_LE(std::abs(status.velocity_dps), 0.5);
  EXPECT_EQ(status.fault, hal::AxisFault::none);
  EXPECT_GT(status.updated.time_since_epoch().count(), 0);
  const SimDriveState state = drive->state();
  EXPECT_EQ(state.target_counts, 30000);
  EXPECT_EQ(state.last_setpoint_velocity, 45000u);
  EXPECT_TRUE(state.last_setpoint_immediate);
}

TEST_F(Cia402AxisTest, NewSetpointHandshakeAndReplacementWhileMoving) {
  start();
  enable();
  axis->move_to(40.0, 20.0);
  ASSERT_TRUE(wait_for(
      [&] { return drive->state().setpoints_accepted == 1 && axis->status().position_deg > 3.0; }));
  EXPECT_FALSE(axis->status().settled);
  axis->move_to(-2.0, 20.0);  // replaces the move in progress
  ASSERT_TRUE(wait_for([&] { return drive->state().setpoints_accepted == 2; }));
  EXPECT_EQ(drive->state().target_counts, -2000);
  ASSERT_TRUE(wait_settled_at(-2.0));
  // Bit 4 up with "change set immediately", then down once acknowledged.
  EXPECT_TRUE(in_order(drive->state().controlwords, {0x003F, 0x002F, 0x003F, 0x002F}));
}

TEST_F(Cia402AxisTest, RepeatedMovesAndSpeedsGoToTheDriveOnlyWhenChanged) {
  start();
  enable();
  const int writes_at_start = drive->state().profile_velocity_writes;  // the set-up's
  axis->move_to(5.0, 45.0);
  ASSERT_TRUE(wait_settled_at(5.0));
  EXPECT_EQ(drive->state().profile_velocity_writes, writes_at_start + 1);
  const int setpoints = drive->state().setpoints_accepted;
  axis->move_to(5.0, 45.0);
  axis->move_to(5.0, 45.0);
  axis->move_to(8.0, 45.0);
  ASSERT_TRUE(wait_settled_at(8.0));
  EXPECT_EQ(drive->state().setpoints_accepted, setpoints + 1);
  EXPECT_EQ(drive->state().profile_velocity_writes, writes_at_start + 1);
  // Above max_speed_dps: capped.
  axis->move_to(12.0, 500.0);
  ASSERT_TRUE(wait_settled_at(12.0));
  EXPECT_EQ(drive->state().last_setpoint_velocity, 90000u);
  EXPECT_EQ(drive->state().profile_velocity_writes, writes_at_start + 2);
}

TEST_F(Cia402AxisTest, HaltStopsTheMoveAndSettles) {
  start();
  enable();
  axis->move_to(80.0, 30.0);
  ASSERT_TRUE(wait_for([&] {
    const auto status = axis->status();
    return status.position_deg > 3.0 && status.velocity_dps > 10.0;
  }));
  axis->halt();
  ASSERT_TRUE(wait_for([&] { return axis->status().settled; }));
  const hal::AxisStatus status = axis->status();
  EXPECT_LT(status.position_deg, 60.0);
  EXPECT_DOUBLE_EQ(status.target_deg, status.position_deg);
  EXPECT_EQ(drive->state().velocity_counts_per_s, 0.0);
  const auto words = drive->state().controlwords;
  EXPECT_TRUE(std::any_of(words.begin(), words.end(), [](auto word) { return word & 0x0100; }));
  // A move clears the halt.
  const double from = status.position_deg;
  axis->move_to(from + 1.0, 30.0);
  EXPECT_TRUE(wait_settled_at(from + 1.0));
}

TEST_F(Cia402AxisTest, DisableSwitchesThePowerStageOffAndIgnoresMoves) {
  start();
  enable();
  axis->disable();
  ASSERT_TRUE(wait_for([&] { return !axis->status().enabled; }));
  ASSERT_TRUE(
      wait_for([&] { return drive->state().power_state == PowerState::ready_to_switch_on; }));
  axis->move_to(10.0, 45.0);  // not enabled: ignored
  enable();
  axis->move_to(4.0, 45.0);
  ASSERT_TRUE(wait_settled_at(4.0));
  EXPECT_EQ(drive->state().setpoints_accepted, 1);
}

TEST_F(Cia402AxisTest, PreconfiguredMappingIsCheckedAndUsed) {
  SimDriveOptions options;
  options.premapped = true;
  Cia402AxisConfig config = test_axis_config();
  config.pdo_mapping = PdoMapping::preconfigured;
  start(options, config);
  enable();
  axis->move_to(3.0, 45.0);
  EXPECT_TRUE(wait_settled_at(3.0));
}

TEST_F(Cia402AxisTest, PreconfiguredMappingThatDiffersIsADriveFault) {
  Cia402AxisConfig config = test_axis_config();
  config.pdo_mapping = PdoMapping::preconfigured;
  start({}, config);
  ASSERT_TRUE(wait_fault(hal::AxisFault::drive_fault));
  EXPECT_THAT(axis->status().fault_detail, HasSubstr("RPDO1 maps 1 objects, expected 2"));
  EXPECT_FALSE(axis->diagnostics().set_up);
}

TEST_F(Cia402AxisTest, DestructionHaltsThenShutsDown) {
  start();
  enable();
  axis->move_to(60.0, 30.0);
  ASSERT_TRUE(wait_for([&] { return axis->status().position_deg > 2.0; }));
  axis.reset();
  ASSERT_TRUE(wait_for([&] {
    const SimDriveState state = drive->state();
    return state.power_state == PowerState::ready_to_switch_on &&
           state.nmt_state == canopen::NmtState::pre_operational;
  }));
  const auto words = drive->state().controlwords;
  ASSERT_FALSE(words.empty());
  EXPECT_EQ(words.back(), 0x0006);
  EXPECT_TRUE(in_order(words, {0x010F, 0x0006}));
  EXPECT_LT(drive->state().position_counts, 60000);
}

TEST_F(Cia402AxisTest, NonFiniteCommandsAreIgnored) {
  start();
  enable();
  axis->move_to(std::numeric_limits<double>::quiet_NaN(), 10.0);
  axis->move_to(10.0, std::numeric_limits<double>::infinity());
  axis->move_to(2.0, 45.0);
  ASSERT_TRUE(wait_settled_at(2.0));
  EXPECT_EQ(drive->state().setpoints_accepted, 1);
}

TEST(Cia402AxisConfigCheck, InvalidConfigurationIsReportedWithoutABusThread) {
  int fds[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
  Cia402AxisConfig config = test_axis_config();
  config.counts_per_deg = 0.0;
  const hal::MonotonicClock clock;
  Cia402Axis axis(config, CanTransport(fds[0]), clock);
  axis.enable();
  axis.move_to(1.0, 1.0);
  const hal::AxisStatus status = axis.status();
  EXPECT_EQ(status.fault, hal::AxisFault::drive_fault);
  EXPECT_THAT(status.fault_detail, HasSubstr("invalid configuration"));
  EXPECT_THAT(status.fault_detail, HasSubstr("counts_per_deg"));
  ::close(fds[1]);
}

TEST(Cia402AxisOpen, MissingInterfaceIsAClearError) {
  Cia402AxisConfig config = test_axis_config();
  config.interface = "nosuchcan7";
  const hal::MonotonicClock clock;
  auto axis = open_cia402_axis(config, clock);
  ASSERT_FALSE(axis);
  EXPECT_THAT(axis.error(), HasSubstr("no network interface 'nosuchcan7'"));
}

}  // namespace
}  // namespace firetrack::drivers::cia402_sim
