// The simulated servo axis fails the way a CiA 402 drive does: a drive
// fault stops it and stays reported until reset with the cause gone; a
// drive that loses its master quick-stops on its own after the heartbeat
// timeout; either way it then holds rather than resume its move. And it
// moves as a real one: its motor lags the profile under acceleration, its
// joint has play on reversal and gives under the jet's torque, and its
// encoder is noisy.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "firetrack/sim/sim_devices.hpp"

namespace firetrack::sim {
namespace {

hal::Timestamp at(double t_s) { return hal::Timestamp(hal::from_seconds(t_s)); }

// Runs the axis in 2 ms steps from t0_s to t1_s.
void run(SimAxis& axis, double t0_s, double t1_s) {
  for (double t = t0_s; t < t1_s - 1e-9; t += 0.002) axis.advance(at(t + 0.002), 0.002);
}

// A drive exactly on its profile, without play, give or noise: for the
// fault behaviour, and as the reference the real drive is measured against.
AxisLimits ideal() {
  AxisLimits limits;
  limits.position_bandwidth_hz = 0.0;
  limits.backlash_deg = 0.0;
  limits.encoder_noise_deg = 0.0;
  return limits;
}

TEST(SimAxis, ADriveFaultStopsTheAxisAndStaysUntilResetWithTheCauseGone) {
  SimAxis axis(ideal(), 0.0);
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
  AxisLimits limits = ideal();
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

TEST(SimAxis, TheMotorLagsTheProfileInProportionToTheAcceleration) {
  // The lag against an ideal drive given the same moves, 0.5 s into the
  // move (still accelerating) and at cruising speed.
  auto lags = [](double acceleration_dps2) {
    AxisLimits reference = ideal();
    reference.max_speed_dps = 100.0;
    reference.max_acceleration_dps2 = acceleration_dps2;
    AxisLimits real = reference;
    real.position_bandwidth_hz = 5.0;
    SimAxis ideal_axis(reference, 0.0);
    SimAxis real_axis(real, 0.0);
    for (SimAxis* axis : {&ideal_axis, &real_axis}) {
      axis->enable();
      axis->move_to(170.0, 40.0);
      run(*axis, 0.0, 0.3);
    }
    const double accelerating = ideal_axis.true_position_deg() - real_axis.true_position_deg();
    for (SimAxis* axis : {&ideal_axis, &real_axis}) run(*axis, 0.3, 2.5);
    const double cruising = ideal_axis.true_position_deg() - real_axis.true_position_deg();
    // The encoder reads the motor, lag and all.
    EXPECT_NEAR(real_axis.status().position_deg, real_axis.true_position_deg(), 0.001);
    return std::pair{accelerating, cruising};
  };
  const double omega = 2.0 * std::numbers::pi * 5.0;
  for (const double a : {30.0, 60.0, 120.0}) {
    const auto [accelerating, cruising] = lags(a);
    EXPECT_NEAR(accelerating, a / (omega * omega), 0.05 * a / (omega * omega)) << a;
    EXPECT_LT(std::abs(cruising), 1e-4) << a;
  }
  EXPECT_NEAR(lags(120.0).first / lags(60.0).first, 2.0, 0.05);
}

TEST(SimAxis, AMoveEndsOnTheTargetAfterOvershootingByAboutTheBrakingLag) {
  AxisLimits limits = ideal();
  limits.position_bandwidth_hz = 5.0;
  SimAxis axis(limits, 0.0);
  axis.enable();
  axis.move_to(20.0, 30.0);
  double furthest_deg = 0.0;
  for (double t = 0.0; t < 3.0; t += 0.002) {
    run(axis, t, t + 0.002);
    furthest_deg = std::max(furthest_deg, axis.true_position_deg());
  }
  const double omega = 2.0 * std::numbers::pi * 5.0;
  EXPECT_GT(furthest_deg - 20.0, 0.5 * limits.max_acceleration_dps2 / (omega * omega));
  EXPECT_LT(furthest_deg - 20.0, 1.5 * limits.max_acceleration_dps2 / (omega * omega));
  EXPECT_EQ(axis.true_position_deg(), 20.0);
  EXPECT_EQ(axis.true_velocity_dps(), 0.0) << "it stands still";
  EXPECT_TRUE(axis.status().settled);
}

TEST(SimAxis, BacklashShowsOnReversalAndNotOnAContinuedMove) {
  AxisLimits limits = ideal();
  limits.backlash_deg = 0.04;
  SimAxis axis(limits, 0.0);
  axis.enable();
  // The joint against the motor, once a move has ended.
  auto offset_after_move_to = [&](double target_deg, double t_s) {
    axis.move_to(target_deg, 30.0);
    run(axis, t_s, t_s + 3.0);
    EXPECT_TRUE(axis.status().settled);
    EXPECT_NEAR(axis.status().position_deg, target_deg, 1e-9) << "the encoder reads the motor";
    return axis.true_position_deg() - target_deg;
  };
  const double up = offset_after_move_to(10.0, 0.0);
  EXPECT_NEAR(up, -0.02, 1e-9) << "dragged behind the motor by half the play";
  EXPECT_NEAR(offset_after_move_to(20.0, 3.0), up, 1e-9) << "a continued move: no change";
  const double down = offset_after_move_to(10.0, 6.0);
  EXPECT_NEAR(down - up, 0.04, 1e-9) << "the reversal takes up the whole play";
  EXPECT_NEAR(offset_after_move_to(5.0, 9.0), down, 1e-9);
}

TEST(SimAxis, ATorqueOnTheJointPressesItAgainstThePlayAndBendsTheGear) {
  AxisLimits limits = ideal();
  limits.backlash_deg = 0.04;
  limits.stiffness_nm_per_deg = 1000.0;
  SimAxis axis(limits, 30.0);
  axis.enable();
  run(axis, 0.0, 0.1);
  const double read_deg = axis.status().position_deg;
  EXPECT_NEAR(axis.true_position_deg(), 30.0, 1e-12) << "no torque: no give";
  axis.set_load_torque(50.0);
  run(axis, 0.1, 0.2);
  EXPECT_NEAR(axis.true_position_deg(), 30.0 + 0.02 + 0.05, 1e-12);
  EXPECT_EQ(axis.status().position_deg, read_deg) << "the encoder on the motor does not see it";
  axis.set_load_torque(-50.0);
  run(axis, 0.2, 0.3);
  EXPECT_NEAR(axis.true_position_deg(), 30.0 - 0.02 - 0.05, 1e-12);
  axis.set_load_torque(0.0);
  run(axis, 0.3, 0.4);
  EXPECT_NEAR(axis.true_position_deg(), 30.0 - 0.02, 1e-12) << "the give goes, the play stays";
  EXPECT_EQ(axis.true_velocity_dps(), 0.0);
}

// The world's clock ends some steps a rounding remainder past the last
// (1e-12 s). The jet's torque, moved by the pressure, bends the gear by a
// step: over such a remainder that read as 10^6 deg/s on a nozzle at rest.
TEST(SimAxis, ATorqueStepOverAClockRemainderIsNoSpeedOfTheJoint) {
  AxisLimits limits = ideal();
  limits.stiffness_nm_per_deg = 1000.0;
  SimAxis axis(limits, 30.0);
  axis.enable();
  axis.set_load_torque(8.0);
  run(axis, 0.0, 0.1);
  ASSERT_EQ(axis.true_velocity_dps(), 0.0);
  axis.set_load_torque(8.1);  // the pressure moved: 1e-4 deg more give
  axis.advance(at(0.1 + 1e-12), 1e-12);
  const double after_remainder_dps = axis.true_velocity_dps();
  axis.advance(at(0.102 + 1e-12), 0.002);
  // The give's 1e-4 deg over the remainder and the step after it.
  EXPECT_LT(std::abs(after_remainder_dps), 0.05);
  EXPECT_NEAR(axis.true_velocity_dps(), 1e-4 / (0.002 + 1e-12), 1e-6);
  EXPECT_NEAR(axis.true_position_deg(), 30.0 + 0.0081, 1e-12);
  axis.advance(at(0.104 + 1e-12), 0.002);
  EXPECT_EQ(axis.true_velocity_dps(), 0.0) << "at rest again";
}

TEST(SimAxis, TheEncoderNoiseHasItsSpreadAndRepeatsWithItsSeed) {
  AxisLimits limits = ideal();
  limits.encoder_noise_deg = 0.01;
  limits.noise_seed = 7;
  auto readings = [](const AxisLimits& given) {
    SimAxis axis(given, 45.0);
    std::vector<double> read;
    for (int i = 0; i < 2000; ++i) {
      axis.advance(at(0.002 * (i + 1)), 0.002);
      read.push_back(axis.status().position_deg);
    }
    return read;
  };
  const std::vector<double> first = readings(limits);
  EXPECT_EQ(readings(limits), first);
  AxisLimits other = limits;
  other.noise_seed = 8;
  EXPECT_NE(readings(other), first);
  double sum = 0.0;
  double squares = 0.0;
  for (double value : first) {
    sum += value - 45.0;
    squares += (value - 45.0) * (value - 45.0);
  }
  const double mean = sum / static_cast<double>(first.size());
  const double spread = std::sqrt(squares / static_cast<double>(first.size()) - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.001);
  EXPECT_NEAR(spread, 0.01, 0.001);
}

}  // namespace
}  // namespace firetrack::sim
