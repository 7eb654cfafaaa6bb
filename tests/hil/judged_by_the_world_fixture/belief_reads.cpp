// Not built: what tests/hil/judged_by_the_world.cmake must find (6 reads of
// the controller's belief of an actuator) and must leave alone (the rest),
// for its own test, hil.judged_by_the_world_finds_beliefs.

void reads(Controller& controller, Bench& bench, const hal::Axis& axis) {
  // Found: straight off status(), across a line break too.
  EXPECT_FALSE(controller.status().valve_open);
  EXPECT_TRUE(bench.controller().status().pump_on);
  const double theta1_deg = controller.status().joints.theta1_deg;
  // Found: through a name bound to the status.
  const control::ControllerStatus& status = controller.status();
  if (status.water_flow) return;
  const auto& same = controller.status();
  EXPECT_FALSE(same.water_kept_in_fault);
  EXPECT_FALSE(status.valve_open);

  // Left alone: the controller's own reports, the world's truth, the
  // devices' status, and comments naming status().valve_open.
  EXPECT_EQ(controller.status().state, SupervisorState::fault);
  EXPECT_EQ(status.fault, TransitionReason::estop);
  EXPECT_TRUE(status.water_not_reaching);
  EXPECT_FALSE(bench.world().water().valve_open);
  EXPECT_FALSE(bench.world().water().pump_on);
  const hal::AxisStatus drive = axis.status();
  EXPECT_TRUE(drive.enabled);
  EXPECT_FALSE(report.status.valve_open_count);
}
