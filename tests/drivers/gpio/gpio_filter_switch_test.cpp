// GpioFilterSwitch: the sequence in its own thread, against the fake chips
// and a fake clock. Each test waits (bounded) for the state the thread must
// reach; none depends on how fast the machine is.

#include "firetrack/drivers/gpio/gpio_filter_switch.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "fake_gpio.hpp"
#include "test_support.hpp"

namespace firetrack::drivers {
namespace {

using hal::FilterPosition;
using testing::eventually;
using testing::FakeGpio;
using testing::ManualClock;

const LineAddress kDirection{"gpiochip0", std::string("DIR")};
const LineAddress kEnable{"gpiochip0", std::string("EN")};
const LineAddress kLimitIn{"gpiochip0", std::string("LIMIT_IN")};
const LineAddress kLimitOut{"gpiochip0", std::string("LIMIT_OUT")};

class GpioFilterSwitchTest : public ::testing::Test {
 protected:
  GpioFilterSwitchTest() { gpio.add_chip("gpiochip0", {"DIR", "EN", "LIMIT_IN", "LIMIT_OUT"}); }

  std::unique_ptr<GpioFilterSwitch> make(bool limits) {
    FilterSettings settings;
    settings.drive = FilterDrive::direction_enable;
    settings.travel_s = 0.5;
    settings.margin_s = 0.25;
    FilterLines lines;
    lines.direction = std::move(gpio.open_output(kDirection, false).value());
    lines.enable = std::move(gpio.open_output(kEnable, false).value());
    if (limits) {
      lines.limit_in = std::move(gpio.open_input(kLimitIn, LineBias::as_is).value());
      lines.limit_out = std::move(gpio.open_input(kLimitOut, LineBias::as_is).value());
    }
    return std::make_unique<GpioFilterSwitch>(
        FilterSequencer(settings, std::move(lines), clock.now()), clock,
        std::chrono::milliseconds(1));
  }

  FakeGpio gpio;
  ManualClock clock;
};

TEST_F(GpioFilterSwitchTest, ARequestShowsAtOnceAndTheMoveEndsWhenTheLimitSwitchCloses) {
  gpio.set_level(kLimitOut, true);
  auto filter = make(true);
  EXPECT_EQ(filter->status().position, FilterPosition::visible);
  clock.advance_s(1.0);
  filter->request(FilterPosition::ir_in);
  EXPECT_EQ(filter->status().requested, FilterPosition::ir_in);
  ASSERT_TRUE(eventually([&] { return gpio.level(kEnable); }));
  gpio.set_level(kLimitOut, false);
  ASSERT_TRUE(eventually([&] { return filter->status().position == FilterPosition::moving; }));
  clock.advance_s(0.2);
  gpio.set_level(kLimitIn, true);
  ASSERT_TRUE(eventually([&] { return filter->status().position == FilterPosition::ir_in; }));
  EXPECT_EQ(filter->status().settled_at, ManualClock::at_s(1.2));
  EXPECT_FALSE(filter->status().fault);
  EXPECT_FALSE(gpio.level(kEnable));
  EXPECT_TRUE(gpio.level(kDirection));
}

TEST_F(GpioFilterSwitchTest, WithoutLimitSwitchesTheMoveEndsAfterTheTravelTime) {
  auto filter = make(false);
  clock.advance_s(2.0);
  filter->request(FilterPosition::visible);
  ASSERT_TRUE(eventually([&] { return filter->status().position == FilterPosition::moving; }));
  EXPECT_TRUE(gpio.level(kEnable));
  clock.advance_s(0.5);
  ASSERT_TRUE(eventually([&] { return filter->status().position == FilterPosition::visible; }));
  EXPECT_EQ(filter->status().settled_at, ManualClock::at_s(2.5));
  EXPECT_FALSE(gpio.level(kEnable));
}

TEST_F(GpioFilterSwitchTest, TheTimeoutIsEnforcedWithoutAnyStatusCall) {
  auto filter = make(true);
  filter->request(FilterPosition::ir_in);
  ASSERT_TRUE(eventually([&] { return gpio.level(kEnable); }));
  clock.advance_s(0.8);
  // No status() call drives this: the thread stops the motor on its own
  // (before it publishes the fault), however long the control loop waits.
  ASSERT_TRUE(eventually([&] { return !gpio.level(kEnable); }));
  ASSERT_TRUE(eventually([&] { return filter->status().fault.has_value(); }));
  const hal::FilterStatus status = filter->status();
  EXPECT_NE(status.fault->find("did not reach ir_in"), std::string::npos) << *status.fault;
  EXPECT_EQ(status.position, FilterPosition::unknown);
}

TEST_F(GpioFilterSwitchTest, DestroyingItMidMoveSwitchesTheMotorOff) {
  auto filter = make(false);
  filter->request(FilterPosition::ir_in);
  ASSERT_TRUE(eventually([&] { return gpio.level(kEnable); }));
  filter.reset();
  EXPECT_FALSE(gpio.level(kEnable));
}

TEST_F(GpioFilterSwitchTest, RequestsAndStatusFromOtherThreadsAreSafe) {
  auto filter = make(true);
  std::atomic<bool> done{false};
  std::thread reader([&] {
    while (!done) (void)filter->status();
  });
  for (int index = 0; index < 2000; ++index) {
    filter->request(index % 2 == 0 ? FilterPosition::ir_in : FilterPosition::visible);
  }
  filter->request(FilterPosition::ir_in);
  gpio.set_level(kLimitIn, true);
  const bool arrived =
      eventually([&] { return filter->status().position == FilterPosition::ir_in; });
  done = true;
  reader.join();
  EXPECT_TRUE(arrived);
  EXPECT_EQ(filter->status().requested, FilterPosition::ir_in);
  EXPECT_FALSE(filter->status().fault);
  EXPECT_TRUE(eventually([&] { return !gpio.level(kEnable); }));
}

}  // namespace
}  // namespace firetrack::drivers
