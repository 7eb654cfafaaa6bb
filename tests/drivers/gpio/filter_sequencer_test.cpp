// The filter's move sequence on the fake chips, stepped with explicit
// times: both drives, with and without limit switches, arrival times,
// timeouts, jams, reversals, failing lines and retries.

#include "firetrack/drivers/gpio/filter_sequencer.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "fake_gpio.hpp"
#include "test_support.hpp"

namespace firetrack::drivers {
namespace {

using hal::FilterPosition;
using testing::FakeGpio;
using testing::LogCapture;
using testing::ManualClock;

const LineAddress kSelect{"gpiochip0", std::string("SELECT")};
const LineAddress kDirection{"gpiochip0", std::string("DIR")};
const LineAddress kEnable{"gpiochip0", std::string("EN")};
const LineAddress kLimitIn{"gpiochip0", std::string("LIMIT_IN")};
const LineAddress kLimitOut{"gpiochip0", std::string("LIMIT_OUT")};

hal::Timestamp at(double seconds_value) { return ManualClock::at_s(seconds_value); }

class GpioFilterSequencerTest : public ::testing::Test {
 protected:
  GpioFilterSequencerTest() {
    gpio.add_chip("gpiochip0", {"SELECT", "DIR", "EN", "LIMIT_IN", "LIMIT_OUT"});
  }

  FilterSettings settings(FilterDrive drive) const {
    FilterSettings filter;
    filter.drive = drive;
    filter.travel_s = 0.5;
    filter.margin_s = 0.25;
    return filter;
  }

  std::unique_ptr<OutputLine> output(const LineAddress& address, bool initial_high = false) {
    return std::move(gpio.open_output(address, initial_high).value());
  }
  std::unique_ptr<InputLine> input(const LineAddress& address) {
    return std::move(gpio.open_input(address, LineBias::as_is).value());
  }

  FilterLines lines(FilterDrive drive, bool limits) {
    FilterLines filter_lines;
    if (drive == FilterDrive::select) {
      filter_lines.select = output(kSelect);
    } else {
      filter_lines.direction = output(kDirection);
      filter_lines.enable = output(kEnable);
    }
    if (limits) {
      filter_lines.limit_in = input(kLimitIn);
      filter_lines.limit_out = input(kLimitOut);
    }
    return filter_lines;
  }

  // The filter resting at `position`, as its limit switches (active high) show.
  void rest_at(FilterPosition position) {
    gpio.set_level(kLimitIn, position == FilterPosition::ir_in);
    gpio.set_level(kLimitOut, position == FilterPosition::visible);
  }

  bool enable_went_high() const {
    const std::vector<bool> levels = gpio.driven_levels(kEnable);
    return std::find(levels.begin(), levels.end(), true) != levels.end();
  }

  FakeGpio gpio;
};

TEST_F(GpioFilterSequencerTest, SelectWithoutLimitSwitchesArrivesAfterTheTravelTime) {
  FilterSequencer filter(settings(FilterDrive::select), lines(FilterDrive::select, false), at(0));
  EXPECT_EQ(filter.status().position, FilterPosition::unknown);
  filter.request(FilterPosition::ir_in, at(1.0));
  EXPECT_TRUE(gpio.level(kSelect));  // in_level high
  EXPECT_EQ(filter.status().requested, FilterPosition::ir_in);
  EXPECT_EQ(filter.status().position, FilterPosition::moving);
  filter.step(at(1.49));
  EXPECT_EQ(filter.status().position, FilterPosition::moving);
  filter.step(at(1.6));  // sampled late: the arrival is still start + travel
  EXPECT_EQ(filter.status().position, FilterPosition::ir_in);
  EXPECT_EQ(filter.status().settled_at, at(1.5));
  EXPECT_FALSE(filter.status().fault);
  EXPECT_FALSE(filter.moving());
}

TEST_F(GpioFilterSequencerTest, TheSelectLevelForTheFilterInIsConfigurable) {
  FilterSettings low_in = settings(FilterDrive::select);
  low_in.in_level_high = false;
  FilterSequencer filter(low_in, lines(FilterDrive::select, false), at(0));
  filter.request(FilterPosition::visible, at(0));
  EXPECT_TRUE(gpio.level(kSelect));
  filter.step(at(0.5));
  filter.request(FilterPosition::ir_in, at(1.0));
  EXPECT_FALSE(gpio.level(kSelect));
}

TEST_F(GpioFilterSequencerTest, DirectionAndEnableDriveTheMotorForTheTravelTimeThenSwitchItOff) {
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, false), at(0));
  filter.request(FilterPosition::visible, at(2.0));
  EXPECT_FALSE(gpio.level(kDirection));  // visible: the level opposite in_level
  EXPECT_TRUE(gpio.level(kEnable));
  filter.step(at(2.4));
  EXPECT_TRUE(gpio.level(kEnable));
  filter.step(at(2.5));
  EXPECT_FALSE(gpio.level(kEnable));
  EXPECT_EQ(filter.status().position, FilterPosition::visible);
  EXPECT_EQ(filter.status().settled_at, at(2.5));
  // Direction is set before the motor is enabled.
  const std::vector<std::string> writes = gpio.journal();
  const auto direction = std::find(writes.begin(), writes.end(), "gpiochip0 line 'DIR'=0");
  const auto enable = std::find(writes.begin(), writes.end(), "gpiochip0 line 'EN'=1");
  EXPECT_LT(direction, enable);
}

TEST_F(GpioFilterSequencerTest, LimitSwitchesGiveTheStartPositionAndConfirmTheArrival) {
  rest_at(FilterPosition::visible);
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, true), at(0.5));
  EXPECT_EQ(filter.status().position, FilterPosition::visible);
  EXPECT_EQ(filter.status().settled_at, at(0.5));

  filter.request(FilterPosition::ir_in, at(1.0));
  EXPECT_TRUE(gpio.level(kDirection));
  EXPECT_TRUE(gpio.level(kEnable));
  EXPECT_EQ(filter.status().position, FilterPosition::visible);  // not left yet
  gpio.set_level(kLimitOut, false);
  filter.step(at(1.1));
  EXPECT_EQ(filter.status().position, FilterPosition::moving);
  gpio.set_level(kLimitIn, true);
  filter.step(at(1.3));
  EXPECT_EQ(filter.status().position, FilterPosition::ir_in);
  EXPECT_EQ(filter.status().settled_at, at(1.3));  // when the switch was seen closed
  EXPECT_FALSE(gpio.level(kEnable));
  EXPECT_FALSE(filter.status().fault);
}

TEST_F(GpioFilterSequencerTest, LimitSwitchesMayBeActiveLow) {
  FilterSettings active_low = settings(FilterDrive::select);
  active_low.limit_active_high = false;
  gpio.set_level(kLimitIn, true);
  gpio.set_level(kLimitOut, false);  // reached
  FilterSequencer filter(active_low, lines(FilterDrive::select, true), at(0));
  EXPECT_EQ(filter.status().position, FilterPosition::visible);
  filter.request(FilterPosition::ir_in, at(1.0));
  gpio.set_level(kLimitOut, true);
  gpio.set_level(kLimitIn, false);
  filter.step(at(1.2));
  EXPECT_EQ(filter.status().position, FilterPosition::ir_in);
}

TEST_F(GpioFilterSequencerTest, NoConfirmationWithinTravelPlusMarginIsAFaultAndTheMotorStops) {
  rest_at(FilterPosition::visible);
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, true), at(0));
  filter.request(FilterPosition::ir_in, at(1.0));
  gpio.set_level(kLimitOut, false);  // it leaves, and never arrives
  filter.step(at(1.75));
  EXPECT_FALSE(filter.status().fault);
  EXPECT_TRUE(gpio.level(kEnable));
  filter.step(at(1.76));
  ASSERT_TRUE(filter.status().fault);
  EXPECT_EQ(*filter.status().fault,
            "did not reach ir_in within 0.75 s (travel_s + margin_s): filter_limit_in never read "
            "reached");
  EXPECT_EQ(filter.status().position, FilterPosition::unknown);
  EXPECT_FALSE(gpio.level(kEnable));
  EXPECT_FALSE(filter.moving());
}

TEST_F(GpioFilterSequencerTest, AJammedFilterThatNeverLeavesSaysSo) {
  rest_at(FilterPosition::ir_in);
  FilterSequencer filter(settings(FilterDrive::select), lines(FilterDrive::select, true), at(0));
  filter.request(FilterPosition::visible, at(1.0));
  filter.step(at(2.0));
  ASSERT_TRUE(filter.status().fault);
  EXPECT_NE(filter.status().fault->find("it never left ir_in"), std::string::npos)
      << *filter.status().fault;
  EXPECT_EQ(filter.status().position, FilterPosition::ir_in);
}

TEST_F(GpioFilterSequencerTest, TheNextSuccessfulMoveClearsAFault) {
  rest_at(FilterPosition::ir_in);
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, true), at(0));
  filter.request(FilterPosition::visible, at(1.0));
  filter.step(at(2.0));
  ASSERT_TRUE(filter.status().fault);
  // The same request again is a retry.
  filter.request(FilterPosition::visible, at(3.0));
  EXPECT_TRUE(filter.moving());
  EXPECT_TRUE(filter.status().fault);  // until the move succeeds
  rest_at(FilterPosition::visible);
  filter.step(at(3.2));
  EXPECT_EQ(filter.status().position, FilterPosition::visible);
  EXPECT_FALSE(filter.status().fault);
  EXPECT_EQ(filter.status().settled_at, at(3.2));
}

TEST_F(GpioFilterSequencerTest, RepeatingTheRequestInProgressDoesNotRestartItsTimeout) {
  rest_at(FilterPosition::visible);
  FilterSequencer filter(settings(FilterDrive::select), lines(FilterDrive::select, true), at(0));
  filter.request(FilterPosition::ir_in, at(1.0));
  filter.request(FilterPosition::ir_in, at(1.5));
  filter.step(at(1.8));
  EXPECT_TRUE(filter.status().fault);
}

TEST_F(GpioFilterSequencerTest, AReversalStopsTheMotorBeforeTheDirectionChanges) {
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, false), at(0));
  filter.request(FilterPosition::ir_in, at(1.0));
  filter.step(at(1.2));
  const std::size_t before = gpio.journal().size();
  filter.request(FilterPosition::visible, at(1.2));
  const std::vector<std::string> writes = gpio.journal();
  const std::vector<std::string> reversal(writes.begin() + static_cast<long>(before), writes.end());
  EXPECT_EQ(reversal, (std::vector<std::string>{"gpiochip0 line 'EN'=0", "gpiochip0 line 'DIR'=0",
                                                "gpiochip0 line 'EN'=1"}));
  filter.step(at(1.69));
  EXPECT_EQ(filter.status().position, FilterPosition::moving);  // the timer restarted
  filter.step(at(1.7));
  EXPECT_EQ(filter.status().position, FilterPosition::visible);
}

TEST_F(GpioFilterSequencerTest, ARequestForWhereTheFilterIsConfirmedDoesNotRunTheMotor) {
  rest_at(FilterPosition::ir_in);
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, true), at(0.25));
  filter.request(FilterPosition::ir_in, at(1.0));
  EXPECT_EQ(filter.status().position, FilterPosition::ir_in);
  EXPECT_EQ(filter.status().requested, FilterPosition::ir_in);
  EXPECT_EQ(filter.status().settled_at, at(0.25));  // it has not moved since
  EXPECT_FALSE(filter.moving());
  EXPECT_FALSE(enable_went_high());
}

TEST_F(GpioFilterSequencerTest, WithoutLimitSwitchesARepeatedRequestChangesNothing) {
  FilterSequencer filter(settings(FilterDrive::select), lines(FilterDrive::select, false), at(0));
  filter.request(FilterPosition::visible, at(0));
  filter.step(at(0.5));
  const std::size_t writes = gpio.journal().size();
  filter.request(FilterPosition::visible, at(3.0));
  EXPECT_FALSE(filter.moving());
  EXPECT_EQ(filter.status().settled_at, at(0.5));
  EXPECT_EQ(gpio.journal().size(), writes);
}

TEST_F(GpioFilterSequencerTest, OnlyEndPositionsCanBeRequested) {
  FilterSequencer filter(settings(FilterDrive::select), lines(FilterDrive::select, false), at(0));
  filter.request(FilterPosition::moving, at(0));
  filter.request(FilterPosition::unknown, at(0));
  EXPECT_FALSE(filter.moving());
  EXPECT_EQ(filter.status().requested, FilterPosition::unknown);
}

TEST_F(GpioFilterSequencerTest, BothLimitSwitchesReachedIsAWiringFault) {
  gpio.set_level(kLimitIn, true);
  gpio.set_level(kLimitOut, true);
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, true), at(0));
  ASSERT_TRUE(filter.status().fault);
  EXPECT_NE(filter.status().fault->find("both limit switches read reached"), std::string::npos);
  filter.request(FilterPosition::ir_in, at(1.0));
  EXPECT_FALSE(filter.moving());
  EXPECT_FALSE(enable_went_high());
  EXPECT_EQ(filter.status().position, FilterPosition::unknown);
}

TEST_F(GpioFilterSequencerTest, ALimitSwitchThatCannotBeReadStopsTheMove) {
  rest_at(FilterPosition::visible);
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, true), at(0));
  filter.request(FilterPosition::ir_in, at(1.0));
  gpio.fail_reads(kLimitIn, true);
  filter.step(at(1.1));
  ASSERT_TRUE(filter.status().fault);
  EXPECT_EQ(*filter.status().fault,
            "filter_limit_in: gpiochip0 line 'LIMIT_IN': read failed: I/O error");
  EXPECT_FALSE(gpio.level(kEnable));
  EXPECT_EQ(filter.status().position, FilterPosition::unknown);
}

TEST_F(GpioFilterSequencerTest, AFailedDriveWriteIsAFaultAndARetryCanSucceed) {
  LogCapture log;
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, false), at(0));
  gpio.fail_writes(kDirection, true);
  // The control loop asks again on every cycle while the fault stands.
  for (int cycle = 0; cycle < 50; ++cycle) filter.request(FilterPosition::ir_in, at(1.0));
  ASSERT_TRUE(filter.status().fault);
  EXPECT_EQ(*filter.status().fault,
            "filter_direction: gpiochip0 line 'DIR': write failed: I/O error");
  EXPECT_FALSE(filter.moving());
  EXPECT_FALSE(enable_went_high());
  EXPECT_EQ(log.count("write failed"), 1);  // logged once, not per cycle
  gpio.fail_writes(kDirection, false);
  filter.request(FilterPosition::ir_in, at(2.0));
  EXPECT_TRUE(filter.moving());
  filter.step(at(2.5));
  EXPECT_EQ(filter.status().position, FilterPosition::ir_in);
  EXPECT_FALSE(filter.status().fault);
}

TEST_F(GpioFilterSequencerTest, AMotorThatCannotBeSwitchedOffIsAFault) {
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, false), at(0));
  filter.request(FilterPosition::ir_in, at(1.0));
  gpio.fail_writes(kEnable, true);
  filter.step(at(1.5));
  EXPECT_EQ(filter.status().position, FilterPosition::ir_in);
  ASSERT_TRUE(filter.status().fault);
  EXPECT_NE(filter.status().fault->find("the motor could not be switched off"), std::string::npos);
}

TEST_F(GpioFilterSequencerTest, ShuttingDownMidMoveSwitchesTheMotorOff) {
  FilterSequencer filter(settings(FilterDrive::direction_enable),
                         lines(FilterDrive::direction_enable, false), at(0));
  filter.request(FilterPosition::ir_in, at(1.0));
  EXPECT_TRUE(gpio.level(kEnable));
  filter.shut_down();
  EXPECT_FALSE(gpio.level(kEnable));
  EXPECT_EQ(filter.status().position, FilterPosition::unknown);
}

}  // namespace
}  // namespace firetrack::drivers
