// The simulated servo axis fails the way a CiA 402 drive does: a drive
// fault stops it and stays reported until reset with the cause gone; a
// drive that loses its master quick-stops on its own after the heartbeat
// timeout; either way it then holds rather than resume its move.

#include <gtest/gtest.h>

#include "firetrack/sim/sim_devices.hpp"

namespace firetrack::sim {
namespace {

hal::Timestamp at(double t_s) { return hal::Timestamp(hal::from_seconds(t_s)); }

// Runs the axis in 2 ms steps from t0_s to t1_s.
void run(SimAxis& axis, double t0_s, double t1_s) {
  for (double t = t0_s; t < t1_s - 1e-9; t += 0.002) axis.advance(at(t + 0.002), 0.002);
}

TEST(SimAxis, ADriveFaultStopsTheAxisAndStaysUntilResetWithTheCauseGone) {
  SimAxis axis(AxisLimits{}, 0.0);
  axis.enable();
  axis.move_to(90.0, 30.0);
  run(axis, 0.0, 1.0);
  ASSERT_GT(axis.true_velocity_dps(), 10.0);
  axis.set_drive_fault(true);
  run(axis, 1.0, 2.0);
  EXPECT_EQ(axis.true_velocity_dps(), 0.0);
  EXPECT_TRUE(axis.halted());
  EXPECT_EQ(axis.status().fault, hal::AxisFault::drive_fault);
  // Commands are refused while faulted.
  const double stopped_at = axis.true_position_deg();
  axis.move_to(0.0, 30.0);
  run(axis, 2.0, 3.0);
  EXPECT_EQ(axis.true_position_deg(), stopped_at);
  // A reset while the cause persists changes nothing.
  axis.reset_fault();
  EXPECT_EQ(axis.status().fault, hal::AxisFault::drive_fault);
  // The cause gone, the fault stays latched until the reset.
  axis.set_drive_fault(false);
  EXPECT_EQ(axis.status().fault, hal::AxisFault::drive_fault);
  axis.reset_fault();
  EXPECT_EQ(axis.status().fault, hal::AxisFault::none);
  run(axis, 3.0, 3.5);
  EXPECT_EQ(axis.true_position_deg(), stopped_at) << "reset, it holds until commanded";
  axis.move_to(0.0, 30.0);
  run(axis, 3.0, 8.0);
  EXPECT_NEAR(axis.true_position_deg(), 0.0, 1e-6);
}

TEST(SimAxis, ADriveThatLosesItsMasterQuickStopsAfterTheHeartbeatTimeout) {
  AxisLimits limits;
  limits.heartbeat_timeout_s = 0.1;
  SimAxis axis(limits, 0.0);
  axis.enable();
  axis.move_to(170.0, 20.0);  // far: still under way when contact is lost
  run(axis, 0.0, 1.0);
  axis.set_communication_lost(true, at(1.0));
  run(axis, 1.0, 1.05);
  // Within the timeout: still moving, not yet reported.
  EXPECT_GT(axis.true_velocity_dps(), 10.0);
  EXPECT_FALSE(axis.halted());
  EXPECT_EQ(axis.status().fault, hal::AxisFault::none);
  run(axis, 1.05, 2.0);
  EXPECT_EQ(axis.status().fault, hal::AxisFault::communication_lost);
  EXPECT_TRUE(axis.halted());
  EXPECT_EQ(axis.true_velocity_dps(), 0.0);
  // Back in touch, it holds: it has forgotten the move it was on.
  axis.set_communication_lost(false, at(2.0));
  run(axis, 2.0, 3.0);
  EXPECT_EQ(axis.status().fault, hal::AxisFault::none);
  EXPECT_TRUE(axis.halted());
  EXPECT_EQ(axis.true_velocity_dps(), 0.0);
}

}  // namespace
}  // namespace firetrack::sim
