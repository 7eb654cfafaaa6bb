// The Modbus axis driver over loopback TCP against simulated drives served
// by libmodbus: moves and scaling in both word orders, settling, halt, the
// velocity estimate, drive faults and their reset, lost communication and
// its recovery, exception responses, slow answers, and two drives on one
// connection.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <memory>

#include "drive_server.hpp"
#include "drive_simulator.hpp"
#include "firetrack/drivers/modbus/modbus_bus.hpp"
#include "firetrack/hal/monotonic_clock.hpp"
#include "test_clocks.hpp"
#include "test_configs.hpp"
#include "wait_for.hpp"

namespace firetrack::drivers::testing {
namespace {

struct TcpRig {
  explicit TcpRig(std::vector<ModbusAxisConfig> axes,
                  const std::function<void(ModbusBusConfig&)>& tune = {}) {
    server = DriveServer::tcp();
    for (const ModbusAxisConfig& axis : axes) {
      drives.push_back(std::make_unique<DriveSimulator>(axis));
      server->add_drive(axis.unit_id, *drives.back());
    }
    server->start();
    ModbusBusConfig config = tcp_bus(server->port());
    if (tune) tune(config);
    bus = std::make_unique<ModbusBus>(config, axes, clock);
  }
  ~TcpRig() {
    server->release();  // a test that fails while answers are held still ends
    bus.reset();
    server->stop();
  }
  hal::Axis& axis(std::size_t index = 0) { return bus->axis(index); }
  DriveSimulator& drive(std::size_t index = 0) { return *drives.at(index); }

  // The bus's clock, which a test skips over a deadline it means to pass
  // (libmodbus's own response timeout stays real); outlives the bus.
  testing_support::SkipAheadClock clock;
  std::unique_ptr<DriveServer> server;
  std::vector<std::unique_ptr<DriveSimulator>> drives;
  std::unique_ptr<ModbusBus> bus;
};

bool enabled_without_fault(const hal::Axis& axis) {
  return wait_for([&] {
    const hal::AxisStatus status = axis.status();
    return status.enabled && status.fault == hal::AxisFault::none;
  });
}

bool settled_at(const hal::Axis& axis, double position_deg) {
  return wait_for([&] {
    const hal::AxisStatus status = axis.status();
    return status.settled && std::abs(status.position_deg - position_deg) < 1e-9 &&
           status.fault == hal::AxisFault::none;
  });
}

std::size_t count_of(const std::vector<std::uint16_t>& words, std::uint16_t value) {
  return static_cast<std::size_t>(std::count(words.begin(), words.end(), value));
}

bool contains_run(const std::vector<std::uint16_t>& words, const std::vector<std::uint16_t>& run) {
  return std::search(words.begin(), words.end(), run.begin(), run.end()) != words.end();
}

TEST(ModbusTcpAxis, ReportsTheDrivePositionInDegreesWithItsSampleTime) {
  const auto before = std::chrono::steady_clock::now();
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.drive().set_position_deg(-12.345);
  ASSERT_TRUE(wait_for([&] { return std::abs(rig.axis().status().position_deg + 12.345) < 1e-9; }));
  const hal::AxisStatus status = rig.axis().status();
  EXPECT_EQ(status.fault, hal::AxisFault::none);
  EXPECT_FALSE(status.enabled);
  EXPECT_GE(status.updated, before);
  EXPECT_LE(status.updated, std::chrono::steady_clock::now());
}

class ModbusTcpWordOrder : public ::testing::TestWithParam<WordOrder> {};

TEST_P(ModbusTcpWordOrder, MovesToTheTargetAtTheScaledSpeedAndSettles) {
  const ModbusAxisConfig config = compact_axis(1, GetParam());
  TcpRig rig({config});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.axis().move_to(-25.5, 100.0);
  // A new target is not settled, whatever the drive said about the last.
  const hal::AxisStatus asked = rig.axis().status();
  EXPECT_FALSE(asked.settled);
  EXPECT_DOUBLE_EQ(asked.target_deg, -25.5);
  ASSERT_TRUE(settled_at(rig.axis(), -25.5));
  EXPECT_DOUBLE_EQ(rig.drive().target_deg(), -25.5);
  EXPECT_DOUBLE_EQ(rig.drive().speed_dps(), 100.0);  // 1000 units at 10 per deg/s
  // -25500 counts, 0xFFFF9C64, in the configured word order.
  const std::uint16_t first = rig.drive().raw_register(RegisterType::holding, 11);
  const std::uint16_t second = rig.drive().raw_register(RegisterType::holding, 12);
  if (GetParam() == WordOrder::high_first) {
    EXPECT_EQ(first, 0xFFFF);
    EXPECT_EQ(second, 0x9C64);
  } else {
    EXPECT_EQ(first, 0x9C64);
    EXPECT_EQ(second, 0xFFFF);
  }
  EXPECT_DOUBLE_EQ(rig.axis().status().target_deg, -25.5);
}

INSTANTIATE_TEST_SUITE_P(BothWordOrders, ModbusTcpWordOrder,
                         ::testing::Values(WordOrder::high_first, WordOrder::low_first),
                         [](const ::testing::TestParamInfo<WordOrder>& info) {
                           return info.param == WordOrder::high_first ? std::string("HighFirst")
                                                                      : std::string("LowFirst");
                         });

TEST(ModbusTcpAxis, MovesWithSeparateRequestsAndA32BitSpeed) {
  TcpRig rig({spread_axis(1, WordOrder::low_first)});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.axis().move_to(40.25, 150.0);
  ASSERT_TRUE(settled_at(rig.axis(), 40.25));
  EXPECT_DOUBLE_EQ(rig.drive().speed_dps(), 150.0);
  // 1500 speed units, low word first.
  EXPECT_EQ(rig.drive().raw_register(RegisterType::holding, 6), 1500);
  EXPECT_EQ(rig.drive().raw_register(RegisterType::holding, 7), 0);
}

TEST(ModbusTcpAxis, WritesEachCommandSequenceOnceAndClampsToTheTravel) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  for (int repeat = 0; repeat < 20; ++repeat) rig.axis().move_to(500.0, 1000.0);
  ASSERT_TRUE(settled_at(rig.axis(), 180.0));  // travel_max_deg, at max_speed_dps
  EXPECT_DOUBLE_EQ(rig.drive().speed_dps(), 200.0);
  // Many polls later the repeated request has still gone out only once.
  const std::uint64_t seen = rig.server->requests_seen();
  ASSERT_TRUE(wait_for([&] { return rig.server->requests_seen() > seen + 20; }));
  const std::vector<std::uint16_t> words = rig.drive().control_words();
  // Enable, then halt (the motion asked for when it was enabled), then the move.
  EXPECT_EQ(words, (std::vector<std::uint16_t>{0x00, 0x01, 0x05, 0x01, 0x03}));
  EXPECT_EQ(count_of(words, 0x03), 1U);
}

TEST(ModbusTcpAxis, HaltStopsTheMoveAndSettlesWhereItStopped) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.axis().move_to(170.0, 10.0);
  ASSERT_TRUE(wait_for([&] { return rig.axis().status().position_deg > 0.2; }));
  EXPECT_FALSE(rig.axis().status().settled);
  rig.axis().halt();
  ASSERT_TRUE(wait_for([&] { return rig.axis().status().settled && !rig.drive().moving(); }));
  const hal::AxisStatus status = rig.axis().status();
  EXPECT_LT(status.position_deg, 170.0);
  EXPECT_DOUBLE_EQ(status.target_deg, status.position_deg);
  EXPECT_EQ(rig.drive().control_words().back(), 0x05);
}

TEST(ModbusTcpAxis, TheVelocityEstimateFollowsAMove) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.axis().move_to(-170.0, 20.0);
  ASSERT_TRUE(wait_for([&] { return rig.axis().status().position_deg < -0.5; }));
  // Loosely: the machine is busy.
  ASSERT_TRUE(wait_for([&] {
    const double velocity = rig.axis().status().velocity_dps;
    return velocity < -5.0 && velocity > -80.0;
  }));
  rig.axis().halt();
  ASSERT_TRUE(wait_for([&] { return rig.axis().status().settled; }));
  EXPECT_FALSE(rig.drive().moving());
}

TEST(ModbusTcpAxis, DropsMotionWhileDisabledAndHoldsWhenEnabledAgain) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).good_answers > 0; }));
  rig.axis().move_to(10.0, 50.0);  // not enabled: dropped, as in the simulator
  EXPECT_DOUBLE_EQ(rig.axis().status().target_deg, 0.0);
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.axis().move_to(100.0, 10.0);
  ASSERT_TRUE(wait_for([&] { return rig.drive().moving(); }));
  rig.axis().disable();
  ASSERT_TRUE(wait_for([&] { return !rig.axis().status().enabled; }));
  EXPECT_FALSE(rig.drive().moving());
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  ASSERT_TRUE(wait_for([&] { return rig.drive().control_words().back() == 0x05; }));
  EXPECT_FALSE(rig.drive().moving());
  EXPECT_LT(rig.drive().position_deg(), 100.0);
  EXPECT_TRUE(wait_for([&] { return rig.axis().status().settled; }));
}

TEST(ModbusTcpAxis, ReportsADriveFaultWithItsCodeAndResetsItOnceTheCauseIsGone) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.drive().inject_fault(0x2310);
  ASSERT_TRUE(wait_for([&] { return rig.axis().status().fault == hal::AxisFault::drive_fault; }));
  const hal::AxisStatus faulted = rig.axis().status();
  EXPECT_NE(faulted.fault_detail.find("code 0x2310"), std::string::npos) << faulted.fault_detail;
  EXPECT_NE(faulted.fault_detail.find("unit 1"), std::string::npos) << faulted.fault_detail;
  EXPECT_FALSE(faulted.enabled);

  // While the cause stays the drive keeps its fault, though the reset went out.
  rig.axis().reset_fault();
  ASSERT_TRUE(wait_for([&] {
    return contains_run(rig.drive().control_words(), {0x00, 0x08, 0x00});
  }));
  EXPECT_TRUE(rig.drive().faulted());
  EXPECT_EQ(rig.axis().status().fault, hal::AxisFault::drive_fault);

  rig.drive().clear_fault_cause();
  rig.axis().reset_fault();
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  EXPECT_FALSE(rig.drive().faulted());
  rig.axis().move_to(5.0, 50.0);
  EXPECT_TRUE(settled_at(rig.axis(), 5.0));
}

TEST(ModbusTcpAxis, SendsNoFaultResetToAHealthyDrive) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  const std::size_t written = rig.drive().control_words().size();
  rig.axis().reset_fault();
  const std::uint64_t seen = rig.server->requests_seen();
  ASSERT_TRUE(wait_for([&] { return rig.server->requests_seen() > seen + 10; }));
  EXPECT_EQ(rig.drive().control_words().size(), written);
  EXPECT_TRUE(rig.drive().enabled());
}

TEST(ModbusTcpAxis, ReportsALimitBitAsLimitReached) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.drive().set_limit(true);
  ASSERT_TRUE(wait_for([&] { return rig.axis().status().fault == hal::AxisFault::limit_reached; }));
  EXPECT_NE(rig.axis().status().fault_detail.find("status bit 4"), std::string::npos);
  rig.drive().set_limit(false);
  EXPECT_TRUE(wait_for([&] { return rig.axis().status().fault == hal::AxisFault::none; }));
}

TEST(ModbusTcpAxis, SilenceIsCommunicationLostAfterTheFailedPollCountAndRecovers) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)}, [](ModbusBusConfig& bus) {
    bus.retries = 0;
    bus.response_timeout_s = 0.1;
    bus.lost_after_s = 60.0;  // only the count applies here
  });
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.server->set_silent(true);
  ASSERT_TRUE(
      wait_for([&] { return rig.axis().status().fault == hal::AxisFault::communication_lost; }));
  const hal::AxisStatus lost = rig.axis().status();
  EXPECT_NE(lost.fault_detail.find("failed polls in a row"), std::string::npos)
      << lost.fault_detail;
  EXPECT_NE(lost.fault_detail.find("no answer within 100 ms"), std::string::npos)
      << lost.fault_detail;
  EXPECT_FALSE(lost.settled);
  const ModbusRequestCounters counters = rig.bus->counters(0);
  EXPECT_GE(counters.timeouts, 3U);
  EXPECT_GE(counters.failed_polls, 3U);

  rig.server->set_silent(false);
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  // Nobody answered, so the connection was closed and opened again.
  const ModbusLinkCounters link = rig.bus->link_counters();
  EXPECT_GE(link.disconnects, 1U);
  EXPECT_GE(link.connects, 2U);
  EXPECT_TRUE(link.connected);
}

TEST(ModbusTcpAxis, NoGoodAnswerWithinTheConfiguredTimeIsCommunicationLost) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)}, [](ModbusBusConfig& bus) {
    bus.retries = 0;
    bus.response_timeout_s = 0.05;
    bus.lost_after_failed_polls = 1000;  // only the time applies here
    bus.lost_after_s = 0.4;
  });
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).good_answers > 0; }));
  rig.server->set_silent(true);
  // Silence in effect (a poll has failed), then past lost_after_s at once.
  const std::uint64_t failed = rig.bus->counters(0).failed_polls;
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).failed_polls > failed; }));
  rig.clock.skip(std::chrono::milliseconds(500));
  ASSERT_TRUE(
      wait_for([&] { return rig.axis().status().fault == hal::AxisFault::communication_lost; }));
  EXPECT_NE(rig.axis().status().fault_detail.find("no good answer for"), std::string::npos)
      << rig.axis().status().fault_detail;
  rig.server->set_silent(false);
  EXPECT_TRUE(wait_for([&] { return rig.axis().status().fault == hal::AxisFault::none; }));
}

TEST(ModbusTcpAxis, CountsExceptionResponsesByCodeAndCarriesOn) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).good_answers > 0; }));
  rig.server->answer_with_exception(MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS, 1);
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).illegal_data_address == 1; }));
  rig.server->answer_with_exception(MODBUS_EXCEPTION_SLAVE_OR_SERVER_FAILURE, 1);
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).slave_failure == 1; }));
  const ModbusRequestCounters counters = rig.bus->counters(0);
  EXPECT_EQ(counters.exceptions(), 2U);
  EXPECT_NE(counters.last_error.find("exception 4 (slave device failure)"), std::string::npos)
      << counters.last_error;
  // Two single failures are not a lost drive; it goes on answering.
  const std::uint64_t good = counters.good_answers;
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).good_answers > good + 5; }));
  EXPECT_EQ(rig.axis().status().fault, hal::AxisFault::none);
}

TEST(ModbusTcpAxis, ADriveThatOnlyAnswersExceptionsIsLostWithTheException) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.server->answer_with_exception(MODBUS_EXCEPTION_ILLEGAL_FUNCTION, 1000000);
  ASSERT_TRUE(
      wait_for([&] { return rig.axis().status().fault == hal::AxisFault::communication_lost; }));
  const std::string detail = rig.axis().status().fault_detail;
  EXPECT_NE(detail.find("exception 1 (illegal function)"), std::string::npos) << detail;
  EXPECT_GE(rig.bus->counters(0).illegal_function, 3U);
}

TEST(ModbusTcpAxis, HalCallsReturnWhileTheDriveHoldsItsAnswer) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)},
             [](ModbusBusConfig& bus) { bus.response_timeout_s = 10.0; });
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).good_answers > 0; }));
  rig.server->hold_answers();
  ASSERT_TRUE(rig.server->wait_until_held());  // the bus thread now waits on the drive
  hal::Axis& axis = rig.axis();
  auto calls = std::async(std::launch::async, [&axis] {
    axis.enable();
    axis.move_to(30.0, 50.0);
    axis.halt();
    axis.reset_fault();
    axis.move_to(12.0, 50.0);
    return axis.status();
  });
  ASSERT_EQ(calls.wait_for(std::chrono::seconds(5)), std::future_status::ready);
  EXPECT_DOUBLE_EQ(calls.get().target_deg, 12.0);
  rig.server->release();
  // The latest requests reach the drive once it answers again.
  EXPECT_TRUE(settled_at(axis, 12.0));
}

TEST(ModbusTcpAxis, ALateAnswerIsCountedAndAFreshConnectionResynchronises) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)}, [](ModbusBusConfig& bus) {
    bus.response_timeout_s = 0.1;
    bus.retries = 0;
    bus.lost_after_failed_polls = 100;
    bus.lost_after_s = 30.0;
  });
  rig.drive().set_position_deg(3.5);
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).good_answers > 0; }));
  rig.server->hold_answers();
  ASSERT_TRUE(rig.server->wait_until_held());
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).timeouts >= 1; }));
  rig.server->release();  // the held answer now arrives, too late
  const std::uint64_t good = rig.bus->counters(0).good_answers;
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).good_answers > good + 5; }));
  EXPECT_EQ(rig.axis().status().fault, hal::AxisFault::none);
  EXPECT_DOUBLE_EQ(rig.axis().status().position_deg, 3.5);
  // The late answer carried the wrong transaction id; rather than take each
  // answer for the next request's, the driver opened a fresh connection.
  const ModbusRequestCounters counters = rig.bus->counters(0);
  EXPECT_GE(counters.invalid_answers, 1U);
  EXPECT_LE(counters.failed_polls, 5U);
  EXPECT_GE(rig.bus->link_counters().disconnects, 1U);
}

TEST(ModbusTcpAxis, ReconnectsWhenTheConnectionDrops) {
  TcpRig rig({compact_axis(1, WordOrder::high_first)});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.server->drop_connection();
  ASSERT_TRUE(wait_for([&] { return rig.bus->link_counters().connects >= 2; }));
  rig.axis().move_to(-3.0, 50.0);
  EXPECT_TRUE(settled_at(rig.axis(), -3.0));
  EXPECT_GE(rig.bus->link_counters().disconnects, 1U);
}

TEST(ModbusTcpAxis, ServesTwoDrivesOnOneConnection) {
  TcpRig rig({compact_axis(1, WordOrder::high_first), spread_axis(2, WordOrder::low_first)});
  ASSERT_EQ(rig.bus->axis_count(), 2U);
  rig.axis(0).enable();
  rig.axis(1).enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis(0)));
  ASSERT_TRUE(enabled_without_fault(rig.axis(1)));
  rig.axis(0).move_to(10.0, 100.0);
  rig.axis(1).move_to(-20.0, 100.0);
  ASSERT_TRUE(settled_at(rig.axis(0), 10.0));
  ASSERT_TRUE(settled_at(rig.axis(1), -20.0));
  EXPECT_DOUBLE_EQ(rig.drive(0).position_deg(), 10.0);
  EXPECT_DOUBLE_EQ(rig.drive(1).position_deg(), -20.0);
  EXPECT_GT(rig.server->requests_for(1), 0U);
  EXPECT_GT(rig.server->requests_for(2), 0U);
}

TEST(ModbusTcpAxis, ReportsAnAbsentServerAsCommunicationLost) {
  // A port nobody listens on: the connection is refused, again and again.
  std::unique_ptr<DriveServer> closed = DriveServer::tcp();
  const int port = closed->port();
  closed.reset();
  ModbusBusConfig config = tcp_bus(port);
  const hal::MonotonicClock clock;
  ModbusBus bus(config, {compact_axis(1, WordOrder::high_first)}, clock);
  ASSERT_TRUE(
      wait_for([&] { return bus.axis(0).status().fault == hal::AxisFault::communication_lost; }));
  EXPECT_NE(bus.axis(0).status().fault_detail.find("cannot open 127.0.0.1:"), std::string::npos)
      << bus.axis(0).status().fault_detail;
  EXPECT_TRUE(wait_for([&] { return bus.link_counters().connect_failures >= 3; }));
  EXPECT_FALSE(bus.link_counters().connected);
}

}  // namespace
}  // namespace firetrack::drivers::testing
