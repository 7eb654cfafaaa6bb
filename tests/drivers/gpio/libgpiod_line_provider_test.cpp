// The libgpiod provider, on the real libgpiod, where there is no such chip
// (always true of the names used here): a clear message naming chip and
// line, never an exception. Its success path runs on chips of an in-memory
// GPIO kernel behind libgpiod's C API (libgpiod_fake_chip_test.cpp) and on
// real lines of a gpio-sim chip (the hardware test).

#include "firetrack/drivers/gpio/libgpiod_line_provider.hpp"

#include <gtest/gtest.h>

#include "firetrack/drivers/gpio/gpio_devices.hpp"
#include "test_support.hpp"

namespace firetrack::drivers {
namespace {

const LineAddress kNowhere{"firetrack-test-no-such-chip", std::string("VALVE")};

TEST(GpioLibgpiodLineProvider, AMissingChipIsAnErrorNamingIt) {
  LibgpiodLineProvider provider;
  const std::string expected = "chip 'firetrack-test-no-such-chip' cannot be opened: ";
  LineResult<std::unique_ptr<InputLine>> input = provider.open_input(kNowhere, LineBias::as_is);
  ASSERT_FALSE(input.has_value());
  EXPECT_EQ(input.error().rfind(expected, 0), 0u) << input.error();
  LineResult<std::unique_ptr<EventLine>> edges =
      provider.open_edge_input(kNowhere, LineBias::pull_up);
  ASSERT_FALSE(edges.has_value());
  EXPECT_EQ(edges.error().rfind(expected, 0), 0u) << edges.error();
  LineResult<std::unique_ptr<OutputLine>> output = provider.open_output(kNowhere, false);
  ASSERT_FALSE(output.has_value());
  EXPECT_EQ(output.error().rfind(expected, 0), 0u) << output.error();
}

TEST(GpioLibgpiodLineProvider, TheFactoryOnTheRealProviderNamesEveryRole) {
  GpioConfig config;
  unsigned int offset = 0;
  for (GpioLine* line :
       {&config.fire_alarm, &config.estop, &config.water_flow, &config.valve, &config.pump,
        &config.relay_fire_confirmed, &config.relay_spraying, &config.relay_fault}) {
    line->address = {"/dev/firetrack-test-no-such-chip", offset++};
  }
  testing::ManualClock clock;
  GpioOpenResult opened = open_gpio_devices(config, clock);
  ASSERT_FALSE(opened.has_value());
  ASSERT_EQ(opened.error().size(), 8u);
  EXPECT_EQ(opened.error().front().rfind(
                "fire_alarm: chip '/dev/firetrack-test-no-such-chip' cannot be opened: ", 0),
            0u)
      << opened.error().front();
  EXPECT_EQ(opened.error().back().rfind("relay_fault: chip ", 0), 0u) << opened.error().back();
}

}  // namespace
}  // namespace firetrack::drivers
