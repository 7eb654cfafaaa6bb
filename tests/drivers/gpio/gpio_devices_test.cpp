// The factory: every configured line opened as the hal object of its role,
// and every line that cannot be opened listed with its role, chip and line.

#include "firetrack/drivers/gpio/gpio_devices.hpp"

#include <gtest/gtest.h>

#include "fake_gpio.hpp"
#include "test_support.hpp"

namespace firetrack::drivers {
namespace {

using hal::FilterPosition;
using testing::eventually;
using testing::FakeGpio;
using testing::ManualClock;

LineAddress named(const std::string& name) { return {"gpiochip0", name}; }

class GpioDevicesTest : public ::testing::Test {
 protected:
  GpioDevicesTest() : gpio(std::make_shared<FakeGpio>()) {
    gpio->add_chip("gpiochip0", {"FIRE_ALARM", "ESTOP", "FLOW", "VALVE", "PUMP", "CONFIRMED",
                                 "SPRAYING", "FAULT", "SELECT", "LIMIT_IN", "LIMIT_OUT"});
    config.fire_alarm.address = named("FIRE_ALARM");
    config.estop.address = named("ESTOP");
    config.estop.bias = LineBias::pull_up;
    config.water_flow.address = named("FLOW");
    config.valve.address = named("VALVE");
    config.pump.address = named("PUMP");
    config.relay_fire_confirmed.address = named("CONFIRMED");
    config.relay_spraying.address = named("SPRAYING");
    config.relay_fault.address = named("FAULT");
    config.relay_fault.initial_high = true;
  }

  void add_select_filter() {
    config.filter = FilterSettings{};
    config.filter->travel_s = 0.5;
    config.filter_select = GpioLine{named("SELECT")};
    config.filter_limit_in = GpioLine{named("LIMIT_IN")};
    config.filter_limit_out = GpioLine{named("LIMIT_OUT")};
  }

  std::shared_ptr<FakeGpio> gpio;
  ManualClock clock;
  GpioConfig config;
};

TEST_F(GpioDevicesTest, OpensEveryRoleAsItsHalObject) {
  add_select_filter();
  gpio->set_level(named("LIMIT_IN"), true);
  GpioOpenResult opened = open_gpio_devices(config, gpio, clock);
  ASSERT_TRUE(opened.has_value()) << opened.error().front();
  GpioDevices& devices = opened.value();

  EXPECT_TRUE(gpio->requested_with_edges(named("FIRE_ALARM")));
  EXPECT_TRUE(gpio->requested(named("ESTOP")));
  EXPECT_FALSE(gpio->requested_with_edges(named("ESTOP")));
  EXPECT_EQ(gpio->bias(named("ESTOP")), LineBias::pull_up);
  for (const char* output : {"VALVE", "PUMP", "CONFIRMED", "SPRAYING", "FAULT", "SELECT"}) {
    EXPECT_TRUE(gpio->requested_as_output(named(output))) << output;
  }
  EXPECT_FALSE(gpio->level(named("VALVE")));
  EXPECT_TRUE(gpio->level(named("FAULT")));  // its configured safe level

  hal::DigitalIn& estop = *devices.estop;
  gpio->set_level(named("ESTOP"), true);
  EXPECT_TRUE(estop.read().high);
  hal::DigitalOut& valve = *devices.valve;
  EXPECT_TRUE(valve.write(true));
  EXPECT_TRUE(gpio->level(named("VALVE")));

  ASSERT_TRUE(devices.filter);
  hal::FilterSwitch& filter = *devices.filter;
  EXPECT_EQ(filter.status().position, FilterPosition::ir_in);
  filter.request(FilterPosition::visible);
  gpio->set_level(named("LIMIT_IN"), false);
  gpio->set_level(named("LIMIT_OUT"), true);
  EXPECT_TRUE(eventually([&] { return filter.status().position == FilterPosition::visible; }));
  EXPECT_FALSE(gpio->level(named("SELECT")));
}

TEST_F(GpioDevicesTest, WithoutAFilterTableThereIsNoFilterSwitch) {
  GpioOpenResult opened = open_gpio_devices(config, gpio, clock);
  ASSERT_TRUE(opened.has_value());
  EXPECT_FALSE(opened.value().filter);
}

TEST_F(GpioDevicesTest, ListsEveryLineThatCannotBeOpenedWithItsRole) {
  add_select_filter();
  config.valve.address = named("VALVE_TYPO");
  config.pump.address = {"gpiochip0", 40u};
  config.water_flow.address = {"gpiochip3", std::string("FLOW")};
  config.filter_limit_out->address = named("LIMIT_OUTT");
  gpio->hold(named("ESTOP"), "other-daemon");
  GpioOpenResult opened = open_gpio_devices(config, gpio, clock);
  ASSERT_FALSE(opened.has_value());
  EXPECT_EQ(opened.error(),
            (std::vector<std::string>{
                "estop: gpiochip0 line 'ESTOP' is busy: already used by 'other-daemon'",
                "water_flow: chip 'gpiochip3' cannot be opened: not found",
                "valve: gpiochip0 line 'VALVE_TYPO' not found",
                "pump: gpiochip0 line 40 does not exist: the chip has 11 lines",
                "filter_limit_out: gpiochip0 line 'LIMIT_OUTT' not found",
            }));
  // Nothing stays requested: the daemon can be restarted with a fixed config.
  EXPECT_FALSE(gpio->requested(named("FIRE_ALARM")));
  EXPECT_FALSE(gpio->requested(named("SELECT")));
}

TEST_F(GpioDevicesTest, AnInvalidConfigIsRefusedBeforeAnyLineIsOpened) {
  config.pump.address = config.valve.address;
  GpioOpenResult opened = open_gpio_devices(config, gpio, clock);
  ASSERT_FALSE(opened.has_value());
  ASSERT_EQ(opened.error().size(), 1u);
  EXPECT_EQ(opened.error().front(), "pump: uses the same line as valve (gpiochip0 line 'VALVE')");
  EXPECT_FALSE(gpio->requested(named("FIRE_ALARM")));
}

TEST_F(GpioDevicesTest, TheFilterMotorStartsOffWhateverTheConfigSays) {
  gpio->add_chip("gpiochip1", {"DIR", "EN"});
  config.filter = FilterSettings{};
  config.filter->drive = FilterDrive::direction_enable;
  config.filter_direction = GpioLine{{"gpiochip1", std::string("DIR")}};
  config.filter_enable = GpioLine{{"gpiochip1", std::string("EN")}};
  config.filter_enable->initial_high = true;
  GpioOpenResult opened = open_gpio_devices(config, gpio, clock);
  ASSERT_TRUE(opened.has_value()) << opened.error().front();
  const std::vector<bool> enable = gpio->driven_levels({"gpiochip1", std::string("EN")});
  ASSERT_FALSE(enable.empty());
  EXPECT_FALSE(enable.front());
}

}  // namespace
}  // namespace firetrack::drivers
