// GpioOutput against the fake chips: requested at its safe level, writes
// that fail return false with their reason, the line is reopened, and the
// safe level is restored on shutdown.

#include "firetrack/drivers/gpio/gpio_output.hpp"

#include <gtest/gtest.h>

#include "fake_gpio.hpp"
#include "test_support.hpp"

namespace firetrack::drivers {
namespace {

using testing::FakeGpio;
using testing::LogCapture;
using testing::ManualClock;

const LineAddress kValve{"gpiochip0", std::string("VALVE")};
const LineAddress kFaultRelay{"gpiochip0", 1u};

class GpioOutputTest : public ::testing::Test {
 protected:
  GpioOutputTest() : gpio(std::make_shared<FakeGpio>()) {
    gpio->add_chip("gpiochip0", {"VALVE", "RELAY_FAULT"});
  }

  std::unique_ptr<GpioOutput> open(const std::string& role, const LineAddress& address,
                                   bool safe_high) {
    LineResult<std::unique_ptr<GpioOutput>> output =
        GpioOutput::open({role, address, safe_high}, gpio, clock);
    EXPECT_TRUE(output.has_value()) << (output ? "" : output.error());
    return output ? std::move(output.value()) : nullptr;
  }

  std::shared_ptr<FakeGpio> gpio;
  ManualClock clock;
};

TEST_F(GpioOutputTest, IsRequestedAtItsSafeLevelAndDrivesWhatItIsGiven) {
  auto relay = open("relay_fault", kFaultRelay, true);
  ASSERT_TRUE(relay);
  EXPECT_TRUE(gpio->requested_as_output(kFaultRelay));
  EXPECT_EQ(gpio->driven_levels(kFaultRelay), std::vector<bool>{true});
  EXPECT_TRUE(relay->write(false));
  EXPECT_FALSE(gpio->level(kFaultRelay));
  EXPECT_TRUE(relay->write(true));
  EXPECT_TRUE(gpio->level(kFaultRelay));
}

TEST_F(GpioOutputTest, GoesBackToItsSafeLevelOnShutdown) {
  auto valve = open("valve", kValve, false);
  ASSERT_TRUE(valve);
  EXPECT_TRUE(valve->write(true));
  valve.reset();
  EXPECT_FALSE(gpio->level(kValve));
  EXPECT_FALSE(gpio->requested(kValve));
}

TEST_F(GpioOutputTest, ABusyLineNamesItsHolder) {
  gpio->hold(kValve, "gpioset");
  LineResult<std::unique_ptr<GpioOutput>> valve =
      GpioOutput::open({"valve", kValve, false}, gpio, clock);
  ASSERT_FALSE(valve.has_value());
  EXPECT_EQ(valve.error(), "valve: gpiochip0 line 'VALVE' is busy: already used by 'gpioset'");
}

TEST_F(GpioOutputTest, AFailedWriteReturnsFalseWithItsReasonAndTheLineIsReopenedLater) {
  LogCapture log;
  auto valve = open("valve", kValve, false);
  ASSERT_TRUE(valve);
  gpio->fail_writes(kValve, true);
  EXPECT_FALSE(valve->write(true));
  EXPECT_EQ(valve->error(), "valve: gpiochip0 line 'VALVE': write failed: I/O error");
  EXPECT_FALSE(gpio->level(kValve));
  gpio->fail_writes(kValve, false);
  EXPECT_FALSE(valve->write(true));  // the reopen is not due yet
  EXPECT_EQ(gpio->open_count(kValve), 1);
  clock.advance_s(1.0);
  EXPECT_TRUE(valve->write(true));
  EXPECT_TRUE(gpio->level(kValve));
  EXPECT_EQ(gpio->open_count(kValve), 2);
  EXPECT_EQ(valve->error(), "");
  EXPECT_TRUE(valve->write(false));
  EXPECT_FALSE(gpio->level(kValve));
  EXPECT_EQ(log.count("valve: gpiochip0 line 'VALVE': write failed"), 1);
  EXPECT_EQ(log.count("valve: working again"), 1);
}

TEST_F(GpioOutputTest, AVanishedChipFailsEveryWriteWithoutThrowing) {
  auto valve = open("valve", kValve, false);
  ASSERT_TRUE(valve);
  gpio->vanish_chip("gpiochip0");
  for (int cycle = 0; cycle < 30; ++cycle) {
    EXPECT_FALSE(valve->write(cycle % 2 == 0));
    clock.advance_s(0.1);
  }
  EXPECT_EQ(valve->error(), "valve: chip 'gpiochip0' cannot be opened: not found");
  valve.reset();  // shutting down with the chip gone is fine too
}

}  // namespace
}  // namespace firetrack::drivers
