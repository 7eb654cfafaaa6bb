// The Modbus axis driver over RTU: libmodbus opens a pseudo-terminal as it
// would a USB RS-485 adapter, and simulated drives answer on its master
// side. Covers moves, damaged answers (bad CRC, garbage), one silent drive
// of two on the line, and a port that vanishes.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "drive_server.hpp"
#include "drive_simulator.hpp"
#include "firetrack/drivers/modbus/modbus_bus.hpp"
#include "firetrack/hal/monotonic_clock.hpp"
#include "pseudo_terminal.hpp"
#include "test_configs.hpp"
#include "wait_for.hpp"

namespace firetrack::drivers::testing {
namespace {

struct RtuRig {
  explicit RtuRig(std::vector<ModbusAxisConfig> axes,
                  const std::function<void(ModbusBusConfig&)>& tune = {}) {
    line = std::make_unique<PseudoTerminal>();
    server = DriveServer::rtu(line->master_fd());
    for (const ModbusAxisConfig& axis : axes) {
      drives.push_back(std::make_unique<DriveSimulator>(axis));
      server->add_drive(axis.unit_id, *drives.back());
    }
    server->start();
    ModbusBusConfig config = rtu_bus(line->slave_path());
    if (tune) tune(config);
    bus = std::make_unique<ModbusBus>(config, axes, clock);
  }
  ~RtuRig() {
    server->release();
    bus.reset();
    server->stop();
  }
  hal::Axis& axis(std::size_t index = 0) { return bus->axis(index); }
  DriveSimulator& drive(std::size_t index = 0) { return *drives.at(index); }

  const hal::MonotonicClock clock;  // outlives the bus
  std::unique_ptr<PseudoTerminal> line;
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

bool answering(const ModbusBus& bus, std::size_t axis, std::uint64_t more_than) {
  return wait_for([&] { return bus.counters(axis).good_answers > more_than; });
}

TEST(ModbusRtuAxis, MovesOverTheSerialLineInBothRegisterLayouts) {
  RtuRig rig({compact_axis(1, WordOrder::low_first)});
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.axis().move_to(33.333, 120.0);
  ASSERT_TRUE(settled_at(rig.axis(), 33.333));
  EXPECT_DOUBLE_EQ(rig.drive().speed_dps(), 120.0);

  RtuRig spread({spread_axis(7, WordOrder::high_first)});
  spread.axis().enable();
  ASSERT_TRUE(enabled_without_fault(spread.axis()));
  spread.axis().move_to(-90.5, 150.0);
  EXPECT_TRUE(settled_at(spread.axis(), -90.5));
}

TEST(ModbusRtuAxis, UsesAPortThatRefusesRs485ModeAsItIs) {
  // A pty, like many USB adapters, has no kernel RS-485 mode.
  RtuRig rig({compact_axis(1, WordOrder::high_first)},
             [](ModbusBusConfig& bus) { bus.rs485_mode = true; });
  rig.drive().set_position_deg(1.25);
  EXPECT_TRUE(wait_for([&] { return std::abs(rig.axis().status().position_deg - 1.25) < 1e-9; }));
  EXPECT_EQ(rig.axis().status().fault, hal::AxisFault::none);
}

TEST(ModbusRtuAxis, CountsABadCrcAndCarriesOn) {
  RtuRig rig({compact_axis(1, WordOrder::high_first)});
  ASSERT_TRUE(answering(*rig.bus, 0, 0));
  rig.server->corrupt_crc(1);
  ASSERT_TRUE(wait_for([&] { return rig.bus->counters(0).crc_errors == 1; }));
  EXPECT_NE(rig.bus->counters(0).last_error.find("Invalid CRC"), std::string::npos)
      << rig.bus->counters(0).last_error;
  ASSERT_TRUE(answering(*rig.bus, 0, rig.bus->counters(0).good_answers + 5));
  EXPECT_EQ(rig.axis().status().fault, hal::AxisFault::none);
}

TEST(ModbusRtuAxis, CountsGarbageAsADamagedAnswerAndCarriesOn) {
  RtuRig rig({compact_axis(1, WordOrder::high_first)});
  ASSERT_TRUE(answering(*rig.bus, 0, 0));
  rig.server->send_garbage(1);
  ASSERT_TRUE(wait_for([&] {
    const ModbusRequestCounters counters = rig.bus->counters(0);
    return counters.invalid_answers + counters.crc_errors >= 1;
  }));
  rig.axis().enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis()));
  rig.axis().move_to(2.0, 50.0);
  EXPECT_TRUE(settled_at(rig.axis(), 2.0));
}

TEST(ModbusRtuAxis, ServesTwoDrivesOnOneLineAndKeepsTheOtherGoingWhenOneFallsSilent) {
  RtuRig rig({compact_axis(1, WordOrder::high_first), compact_axis(2, WordOrder::high_first)},
             [](ModbusBusConfig& bus) {
               bus.retries = 0;
               bus.response_timeout_s = 0.1;
             });
  rig.axis(0).enable();
  rig.axis(1).enable();
  ASSERT_TRUE(enabled_without_fault(rig.axis(0)));
  ASSERT_TRUE(enabled_without_fault(rig.axis(1)));
  rig.axis(0).move_to(15.0, 100.0);
  rig.axis(1).move_to(-15.0, 100.0);
  ASSERT_TRUE(settled_at(rig.axis(0), 15.0));
  ASSERT_TRUE(settled_at(rig.axis(1), -15.0));

  rig.server->silence_unit(2, true);
  ASSERT_TRUE(
      wait_for([&] { return rig.axis(1).status().fault == hal::AxisFault::communication_lost; }));
  EXPECT_NE(rig.axis(1).status().fault_detail.find("unit 2"), std::string::npos);
  // The other drive on the line still answers and moves.
  rig.axis(0).move_to(-5.0, 100.0);
  ASSERT_TRUE(settled_at(rig.axis(0), -5.0));
  EXPECT_EQ(rig.axis(0).status().fault, hal::AxisFault::none);

  rig.server->silence_unit(2, false);
  EXPECT_TRUE(wait_for([&] { return rig.axis(1).status().fault == hal::AxisFault::none; }));
}

TEST(ModbusRtuAxis, AVanishedPortIsCommunicationLost) {
  RtuRig rig({compact_axis(1, WordOrder::high_first)});
  ASSERT_TRUE(answering(*rig.bus, 0, 0));
  const std::string device = rig.line->slave_path();
  rig.server->stop();
  rig.line->vanish();
  ASSERT_TRUE(
      wait_for([&] { return rig.axis().status().fault == hal::AxisFault::communication_lost; }));
  EXPECT_NE(rig.axis().status().fault_detail.find(device), std::string::npos)
      << rig.axis().status().fault_detail;
  EXPECT_TRUE(wait_for([&] { return rig.bus->link_counters().connect_failures >= 1; }));
  EXPECT_FALSE(rig.bus->link_counters().connected);
}

}  // namespace
}  // namespace firetrack::drivers::testing
