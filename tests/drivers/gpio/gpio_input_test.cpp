// GpioInput against the fake chips: levels as they are, pulses between two
// reads caught on an edge line, and failing or vanished lines reported as
// unreadable with their reason, logged without flooding, and reopened.

#include "firetrack/drivers/gpio/gpio_input.hpp"

#include <gtest/gtest.h>

#include "fake_gpio.hpp"
#include "test_support.hpp"

namespace firetrack::drivers {
namespace {

using testing::FakeGpio;
using testing::LogCapture;
using testing::ManualClock;

const LineAddress kAlarm{"gpiochip0", std::string("FIRE_ALARM")};
const LineAddress kEstop{"gpiochip0", 1u};

class GpioInputTest : public ::testing::Test {
 protected:
  GpioInputTest() : gpio(std::make_shared<FakeGpio>()) {
    gpio->add_chip("gpiochip0", {"FIRE_ALARM", "ESTOP", "FLOW"});
  }

  std::unique_ptr<GpioInput> open(const std::string& role, const LineAddress& address,
                                  bool catch_pulses, LineBias bias = LineBias::as_is) {
    LineResult<std::unique_ptr<GpioInput>> input =
        GpioInput::open({role, address, bias, catch_pulses}, gpio, clock);
    EXPECT_TRUE(input.has_value()) << (input ? "" : input.error());
    return input ? std::move(input.value()) : nullptr;
  }

  std::shared_ptr<FakeGpio> gpio;
  ManualClock clock;
};

TEST_F(GpioInputTest, ReadsTheElectricalLevelAsItIs) {
  auto estop = open("estop", kEstop, false, LineBias::pull_up);
  ASSERT_TRUE(estop);
  EXPECT_TRUE(gpio->requested(kEstop));
  EXPECT_FALSE(gpio->requested_with_edges(kEstop));
  EXPECT_EQ(gpio->bias(kEstop), LineBias::pull_up);
  gpio->set_level(kEstop, true);
  EXPECT_TRUE(estop->read().high);
  EXPECT_TRUE(estop->read().readable);
  gpio->set_level(kEstop, false);
  EXPECT_FALSE(estop->read().high);
  EXPECT_EQ(estop->error(), "");
}

TEST_F(GpioInputTest, AnOpenFailureNamesTheRoleChipAndLine) {
  LineResult<std::unique_ptr<GpioInput>> missing =
      GpioInput::open({"water_flow", {"gpiochip0", std::string("NOPE")}, {}, false}, gpio, clock);
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error(), "water_flow: gpiochip0 line 'NOPE' not found");
  LineResult<std::unique_ptr<GpioInput>> no_chip =
      GpioInput::open({"estop", {"gpiochip7", 1u}, {}, false}, gpio, clock);
  ASSERT_FALSE(no_chip.has_value());
  EXPECT_EQ(no_chip.error(), "estop: chip 'gpiochip7' cannot be opened: not found");
}

TEST_F(GpioInputTest, APulseBetweenTwoReadsIsReportedOnce) {
  auto alarm = open("fire_alarm", kAlarm, true);
  ASSERT_TRUE(alarm);
  EXPECT_TRUE(gpio->requested_with_edges(kAlarm));
  EXPECT_FALSE(alarm->read().high);
  gpio->pulse(kAlarm);  // high and back to low before the next read
  EXPECT_FALSE(gpio->level(kAlarm));
  EXPECT_TRUE(alarm->read().high);
  EXPECT_FALSE(alarm->read().high);
  EXPECT_FALSE(alarm->read().high);
}

TEST_F(GpioInputTest, ADropOutBetweenTwoReadsIsReportedOnceToo) {
  gpio->set_level(kAlarm, true);
  auto alarm = open("fire_alarm", kAlarm, true);
  ASSERT_TRUE(alarm);
  EXPECT_TRUE(alarm->read().high);
  gpio->pulse(kAlarm);  // low and back to high
  EXPECT_FALSE(alarm->read().high);
  EXPECT_TRUE(alarm->read().high);
}

TEST_F(GpioInputTest, AnOrdinaryChangeIsReportedAsItIs) {
  auto alarm = open("fire_alarm", kAlarm, true);
  ASSERT_TRUE(alarm);
  EXPECT_FALSE(alarm->read().high);
  gpio->set_level(kAlarm, true);
  EXPECT_TRUE(alarm->read().high);
  EXPECT_TRUE(alarm->read().high);
  gpio->set_level(kAlarm, false);
  EXPECT_FALSE(alarm->read().high);
  // Up, down and up again: it did not come back, so the level now counts.
  gpio->set_level(kAlarm, true);
  gpio->set_level(kAlarm, false);
  gpio->set_level(kAlarm, true);
  EXPECT_TRUE(alarm->read().high);
  EXPECT_TRUE(alarm->read().high);
}

TEST_F(GpioInputTest, AnEdgeToTheLevelAlreadyReportedInventsNoPulse) {
  auto alarm = open("fire_alarm", kAlarm, true);
  ASSERT_TRUE(alarm);
  gpio->set_level(kAlarm, true);  // before the first read: that read sees it
  EXPECT_TRUE(alarm->read().high);
  EXPECT_EQ(gpio->pending_edges(kAlarm), 0u);
  gpio->set_level(kAlarm, false);
  EXPECT_FALSE(alarm->read().high);
  EXPECT_FALSE(alarm->read().high);
}

TEST_F(GpioInputTest, AChatteringLineCannotHoldUpARead) {
  auto alarm = open("fire_alarm", kAlarm, true);
  ASSERT_TRUE(alarm);
  EXPECT_FALSE(alarm->read().high);
  gpio->chatter(kAlarm, 1000);
  EXPECT_TRUE(alarm->read().readable);
  EXPECT_EQ(gpio->pending_edges(kAlarm), 1000u - GpioInput::kMaxEdgesPerRead);
  for (int read_count = 0; read_count < 20; ++read_count) (void)alarm->read();
  EXPECT_EQ(gpio->pending_edges(kAlarm), 0u);
}

TEST_F(GpioInputTest, AFailingReadIsUnreadableWithItsReasonAndLoggedWithoutFlooding) {
  LogCapture log;
  auto estop = open("estop", kEstop, false);
  ASSERT_TRUE(estop);
  gpio->set_level(kEstop, true);
  gpio->fail_reads(kEstop, true);
  const hal::InputReading failed = estop->read();
  EXPECT_FALSE(failed.readable);
  EXPECT_FALSE(failed.high);
  EXPECT_EQ(estop->error(), "estop: gpiochip0 line 1: read failed: I/O error");
  // A failing line at every cycle for 9 s: one message; at 10 s, a reminder.
  for (int cycle = 0; cycle < 90; ++cycle) {
    clock.advance_s(0.1);
    EXPECT_FALSE(estop->read().readable);
  }
  EXPECT_EQ(log.count("estop: gpiochip0 line 1: read failed"), 1);
  clock.advance_s(1.1);
  EXPECT_FALSE(estop->read().readable);
  EXPECT_EQ(log.count("still failing"), 1);
  gpio->fail_reads(kEstop, false);
  clock.advance_s(1.0);
  const hal::InputReading recovered = estop->read();
  EXPECT_TRUE(recovered.readable);
  EXPECT_TRUE(recovered.high);
  EXPECT_EQ(estop->error(), "");
  EXPECT_EQ(log.count("estop: working again"), 1);
}

TEST_F(GpioInputTest, AVanishedChipIsUnreadableUntilItComesBack) {
  auto alarm = open("fire_alarm", kAlarm, true);
  ASSERT_TRUE(alarm);
  EXPECT_TRUE(alarm->read().readable);
  gpio->vanish_chip("gpiochip0");
  EXPECT_FALSE(alarm->read().readable);
  EXPECT_NE(alarm->error().find("the device is gone"), std::string::npos) << alarm->error();
  clock.advance_s(1.0);
  EXPECT_FALSE(alarm->read().readable);
  EXPECT_EQ(alarm->error(), "fire_alarm: chip 'gpiochip0' cannot be opened: not found");
  gpio->restore_chip("gpiochip0");
  gpio->set_level(kAlarm, true);
  EXPECT_FALSE(alarm->read().readable);  // the next reopen is not due yet
  clock.advance_s(1.0);
  const hal::InputReading back = alarm->read();
  EXPECT_TRUE(back.readable);
  EXPECT_TRUE(back.high);
  EXPECT_TRUE(gpio->requested_with_edges(kAlarm));
  EXPECT_EQ(gpio->open_count(kAlarm), 2);
}

}  // namespace
}  // namespace firetrack::drivers
