// The bench's simulated devices run by themselves on the clock they are
// given, caught up whenever they are used.

#include "firetrack/sim/bench_devices.hpp"

#include <gtest/gtest.h>

#include "firetrack/sim/virtual_clock.hpp"

namespace firetrack::sim {
namespace {

class BenchDevices : public ::testing::Test {
 protected:
  void wait(double seconds_value) { clock_.set(clock_.now() + hal::from_seconds(seconds_value)); }
  VirtualClock clock_;
};

TEST_F(BenchDevices, AnAxisMovesAtItsSpeedAsTheClockRuns) {
  AxisLimits limits;
  limits.max_speed_dps = 10.0;
  limits.max_acceleration_dps2 = 1000.0;
  BenchAxis axis(limits, 0.0, clock_);
  axis.enable();
  axis.move_to(20.0, 10.0);
  wait(1.0);
  EXPECT_NEAR(axis.status().position_deg, 10.0, 0.2);
  EXPECT_FALSE(axis.status().settled);
  // Within the encoder's noise (1 mdeg) of the target.
  wait(1.5);
  EXPECT_NEAR(axis.status().position_deg, 20.0, 5e-3);
  EXPECT_TRUE(axis.status().settled);
  // A long pause (hours) is caught up without replaying it step by step.
  wait(4.0 * 3600.0);
  EXPECT_NEAR(axis.status().position_deg, 20.0, 5e-3);
}

TEST_F(BenchDevices, TheFilterArrivesAfterItsTravelTime) {
  BenchFilter filter(0.3, clock_);
  filter.request(hal::FilterPosition::ir_in);
  EXPECT_EQ(filter.status().position, hal::FilterPosition::moving);
  wait(0.2);
  EXPECT_EQ(filter.status().position, hal::FilterPosition::moving);
  wait(0.2);
  const hal::FilterStatus arrived = filter.status();
  EXPECT_EQ(arrived.position, hal::FilterPosition::ir_in);
  EXPECT_EQ(arrived.settled_at, clock_.now());
}

TEST_F(BenchDevices, TheFlowSwitchFollowsTheValveOnceThePipeHasFilled) {
  SimDigitalOut valve;
  BenchFlowSwitch flow(valve, {.valve_active_high = true, .flow_active_high = false}, 0.5, clock_);
  EXPECT_TRUE(flow.read().high);  // active low: no flow reads high
  valve.write(true);
  EXPECT_TRUE(flow.read().high);
  wait(0.6);
  EXPECT_FALSE(flow.read().high);
  valve.write(false);
  EXPECT_TRUE(flow.read().high);
}

}  // namespace
}  // namespace firetrack::sim
