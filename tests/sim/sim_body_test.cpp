// The simulated robot's body in the world: the jet's reaction bends the
// joints only while water flows, halted joints stand still, and a frame's
// timestamp is off its true exposure by the configured offset and jitter.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/sim_world.hpp"
#include "sim_test_world.hpp"

namespace firetrack::sim {
namespace {

geometry::RobotGeometry robot() { return sim_test::roof_robot(); }

TEST(SimBody, TheJetsReactionBendsJoint2OnlyWhileWaterFlows) {
  Scenario scenario;
  scenario.robot.backlash_deg = 0.0;
  scenario.robot.encoder_noise_deg = 0.0;
  // A supply that answers at once and holds its pressure: the water is on
  // or off, so that the bend follows it alone.
  scenario.supply.pump_run_up_s = 0.0;
  scenario.supply.valve_stroke_s = 0.0;
  scenario.supply.pulsation = 0.0;
  SimWorld world(scenario, robot(), SimWiring{});
  world.devices().elevation.enable();
  world.devices().elevation.move_to(60.0, 30.0);
  world.advance_to(3.0);
  // The joint against what its encoder reads.
  auto bend = [&world] {
    return world.true_joints().theta2_deg - world.devices().elevation.status().position_deg;
  };
  EXPECT_NEAR(bend(), 0.0, 0.0005);
  world.devices().pump.write(true);
  world.devices().valve.write(true);
  world.advance_to(4.0);
  ASSERT_TRUE(world.water().flowing);
  const double expected_deg = scenario.robot.joint2_reaction_torque_nm_per_mpa *
                              world.water().pressure_mpa /
                              scenario.robot.drive_stiffness_nm_per_deg;
  EXPECT_GT(expected_deg, 0.01);
  EXPECT_NEAR(bend(), expected_deg, 0.0006);
  world.devices().valve.write(false);
  world.advance_to(5.0);
  EXPECT_NEAR(bend(), 0.0, 0.0005);
}

TEST(SimBody, HaltedJointsStandStill) {
  SimWorld world(Scenario{}, robot(), SimWiring{});
  world.devices().azimuth.enable();
  world.devices().elevation.enable();
  world.devices().azimuth.move_to(90.0, 30.0);
  world.devices().elevation.move_to(80.0, 30.0);
  world.advance_to(1.0);
  EXPECT_GT(std::abs(world.true_joint_speeds().theta1_dps), 10.0);
  EXPECT_GT(std::abs(world.true_joint_speeds().theta2_dps), 10.0);
  world.devices().azimuth.halt();
  world.devices().elevation.halt();
  world.advance_to(2.5);
  EXPECT_EQ(world.true_joint_speeds().theta1_dps, 0.0);
  EXPECT_EQ(world.true_joint_speeds().theta2_dps, 0.0);
  const geometry::JointAngles stopped = world.true_joints();
  world.advance_to(3.5);
  EXPECT_EQ(world.true_joints().theta1_deg, stopped.theta1_deg);
  EXPECT_EQ(world.true_joints().theta2_deg, stopped.theta2_deg);
}

// Each frame's timestamp less its true exposure time (frame n at n / fps),
// for the first `count` frames after the first second.
std::vector<double> stamp_errors_ms(const Scenario& scenario, int count) {
  SimWorld world(scenario, robot(), SimWiring{});
  world.advance_to(1.0);
  std::vector<double> errors_ms;
  double previous_s = -1.0;
  hal::Frame frame;
  while (static_cast<int>(errors_ms.size()) < count) {
    EXPECT_EQ(world.devices().camera.wait_for_frame(hal::from_seconds(1.0), frame),
              hal::CameraResult::frame);
    const double stamp_s = hal::seconds(frame.captured.time_since_epoch());
    EXPECT_GT(stamp_s, previous_s) << "stamps only increase";
    EXPECT_LE(stamp_s, world.now_s()) << "never stamped after delivery";
    previous_s = stamp_s;
    const double exposed_s = static_cast<double>(frame.sequence) / scenario.camera.fps;
    errors_ms.push_back(1000.0 * (stamp_s - exposed_s));
  }
  return errors_ms;
}

TEST(SimCameraClock, FrameStampsAreOffTheirExposureByTheOffsetWithinTheJitter) {
  Scenario scenario;
  scenario.camera.timestamp_offset_ms = 22.0;
  scenario.camera.timestamp_jitter_ms = 8.0;
  const std::vector<double> errors = stamp_errors_ms(scenario, 400);
  const auto [lowest, highest] = std::minmax_element(errors.begin(), errors.end());
  EXPECT_GE(*lowest, 22.0 - 8.0 - 1e-6);
  EXPECT_LE(*highest, 22.0 + 8.0 + 1e-6);
  // It does jitter, over most of its range, about the offset.
  EXPECT_LT(*lowest, 22.0 - 6.0);
  EXPECT_GT(*highest, 22.0 + 6.0);
  double sum = 0.0;
  for (double error : errors) sum += error;
  EXPECT_NEAR(sum / static_cast<double>(errors.size()), 22.0, 1.0);
  // The same seed, the same stamps.
  EXPECT_EQ(stamp_errors_ms(scenario, 50),
            std::vector<double>(errors.begin(), errors.begin() + 50));
}

TEST(SimCameraClock, WithoutOffsetOrJitterAFrameIsStampedAtItsExposure) {
  Scenario scenario;
  scenario.camera.timestamp_offset_ms = 0.0;
  scenario.camera.timestamp_jitter_ms = 0.0;
  for (double error : stamp_errors_ms(scenario, 50)) EXPECT_NEAR(error, 0.0, 1e-6);
}

}  // namespace
}  // namespace firetrack::sim
