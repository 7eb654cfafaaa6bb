// The Modbus driver against a real drive, for commissioning. Set
// FIRETRACK_MODBUS_TEST_CONFIG to a TOML file with a [bus] table and an
// [axis] table (the keys of docs/hardware-modbus.md); the tests skip
// without it. The move test also needs FIRETRACK_MODBUS_ALLOW_MOTION=1 and
// turns the axis by FIRETRACK_MODBUS_TEST_MOVE_DEG (default 1) and back.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include "firetrack/config/toml_reader.hpp"
#include "firetrack/drivers/modbus/modbus_bus.hpp"
#include "firetrack/drivers/modbus/modbus_section.hpp"
#include "firetrack/hal/monotonic_clock.hpp"

namespace firetrack::drivers {
namespace {

struct HardwareSettings {
  ModbusBusConfig bus;
  ModbusAxisConfig axis;
};

// The settings from the file named by the environment, or the reason to skip.
std::optional<HardwareSettings> hardware_settings(std::string& why_not) {
  const char* path = std::getenv("FIRETRACK_MODBUS_TEST_CONFIG");
  if (path == nullptr || *path == '\0') {
    why_not =
        "no drive configured: set FIRETRACK_MODBUS_TEST_CONFIG to a TOML file with "
        "[bus] and [axis] tables to test a real Modbus drive";
    return std::nullopt;
  }
  config::TomlDocument document = config::TomlDocument::load(path);
  HardwareSettings settings;
  config::TableReader root = document.root();
  if (auto bus = root.required_table("bus")) settings.bus = read_modbus_bus_section(*bus);
  if (auto axis = root.required_table("axis")) settings.axis = read_modbus_axis_section(*axis);
  document.throw_if_issues();  // a broken file is a failure, not a skip
  return settings;
}

bool wait_for(const std::function<bool()>& condition, double seconds) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= give_up) return condition();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

TEST(ModbusHardware, ReadsStatusAndPositionFromTheDrive) {
  std::string why_not;
  const std::optional<HardwareSettings> settings = hardware_settings(why_not);
  if (!settings) GTEST_SKIP() << why_not;
  const hal::MonotonicClock clock;
  ModbusBus bus(settings->bus, {settings->axis}, clock);
  ASSERT_TRUE(wait_for([&] { return bus.counters(0).good_answers > 3; }, 5.0))
      << bus.axis(0).status().fault_detail << " / " << bus.counters(0).last_error;
  const hal::AxisStatus status = bus.axis(0).status();
  EXPECT_NE(status.fault, hal::AxisFault::communication_lost) << status.fault_detail;
  EXPECT_TRUE(std::isfinite(status.position_deg));
  std::printf("position %.4f deg, enabled %d, fault %s\n", status.position_deg,
              status.enabled ? 1 : 0, status.fault_detail.c_str());
}

TEST(ModbusHardware, MovesByASmallStepAndBack) {
  std::string why_not;
  const std::optional<HardwareSettings> settings = hardware_settings(why_not);
  if (!settings) GTEST_SKIP() << why_not;
  const char* allow = std::getenv("FIRETRACK_MODBUS_ALLOW_MOTION");
  if (allow == nullptr || std::string(allow) != "1") {
    GTEST_SKIP() << "set FIRETRACK_MODBUS_ALLOW_MOTION=1 to let the test move the axis";
  }
  const char* step_text = std::getenv("FIRETRACK_MODBUS_TEST_MOVE_DEG");
  const double step_deg = step_text != nullptr ? std::atof(step_text) : 1.0;
  const hal::MonotonicClock clock;
  ModbusBus bus(settings->bus, {settings->axis}, clock);
  hal::Axis& axis = bus.axis(0);
  ASSERT_TRUE(wait_for([&] { return bus.counters(0).good_answers > 3; }, 5.0));
  axis.enable();
  ASSERT_TRUE(wait_for([&] { return axis.status().enabled; }, 5.0)) << axis.status().fault_detail;
  const double start_deg = axis.status().position_deg;
  const double tolerance_deg = settings->axis.in_position_tolerance_deg;
  for (const double target_deg : {start_deg + step_deg, start_deg}) {
    axis.move_to(target_deg, 5.0);
    ASSERT_TRUE(wait_for(
        [&] {
          const hal::AxisStatus status = axis.status();
          return status.settled && std::abs(status.position_deg - target_deg) <= tolerance_deg;
        },
        10.0 + std::abs(step_deg) / 5.0))
        << axis.status().fault_detail;
  }
  axis.halt();
  axis.disable();
  wait_for([&] { return !axis.status().enabled; }, 2.0);
}

}  // namespace
}  // namespace firetrack::drivers
