// The closed loop with TrackConfig::loop = launch_aim: every landing point
// put down to the aim its water left at (AimTracker::add_launched_landing).

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "firetrack/control/aim_tracker.hpp"

namespace firetrack::control {
namespace {

hal::Timestamp at(double seconds) { return hal::Timestamp(hal::from_seconds(seconds)); }

constexpr double kBearingDeg = 45.0;
constexpr double kSlopeMPerDeg = 2.0;
constexpr double kFrameS = 0.04;

Eigen::Vector2d on_bearing(double range_m, double bearing_deg = kBearingDeg) {
  const double rad = bearing_deg * std::numbers::pi / 180.0;
  return {range_m * std::cos(rad), range_m * std::sin(rad)};
}

// `count` points one frame apart from `first_s`, all of water that left
// at (45, 60) at `launched_s` and landed `range_m` out on 45 deg.
void add_points(AimTracker& tracker, int count, double range_m, double first_s, double launched_s) {
  for (int i = 0; i < count; ++i) {
    tracker.add_launched_landing(on_bearing(range_m), at(first_s + kFrameS * i), at(launched_s),
                                 {45.0, 60.0}, kSlopeMPerDeg);
  }
}

TrackConfig launch_config() {
  TrackConfig config;
  config.loop = TrackLoop::launch_aim;
  config.deadband_m = 0.0;
  config.launch_gain = 0.5;
  config.launch_window_s = 1.0;
  config.launch_correction_period_s = 0.5;
  return config;
}

// A jet whose water lands on the bearing of joint 1 (45 deg at 45 deg), at
// base_range_m(launch time) + 2 m per degree of joint 2 above 60, seen
// flight_s after it left. The loop aims at a fire 45 m out on 45 deg; the
// commands it gives take effect at once.
struct LaunchWorld {
  double flight_s = 2.0;
  std::function<double(double)> base_range_m = [](double) { return 40.0; };

  Eigen::Vector2d landing_of(const geometry::JointAngles& aim, double launched_s) const {
    return on_bearing(base_range_m(launched_s) + kSlopeMPerDeg * (aim.theta2_deg - 60.0),
                      kBearingDeg + (aim.theta1_deg - 45.0));
  }
};

struct LoopRun {
  std::vector<geometry::JointAngles> commands;  // one per frame
  std::vector<double> times_s;
};

LoopRun run_loop(AimTracker& tracker, const LaunchWorld& world, double duration_s) {
  const Eigen::Vector2d fire = on_bearing(45.0);
  LoopRun run;
  geometry::JointAngles command{45.0, 60.0};
  tracker.start(command, at(0.0));
  for (double t = 0.0; t < duration_s; t += kFrameS) {
    const double launched_s = t - world.flight_s;
    if (launched_s >= 0.0) {
      // The command in force when the water left.
      geometry::JointAngles aim{45.0, 60.0};
      for (std::size_t i = 0; i < run.times_s.size() && run.times_s[i] <= launched_s; ++i) {
        aim = run.commands[i];
      }
      tracker.add_launched_landing(world.landing_of(aim, launched_s), at(t), at(launched_s), aim,
                                   kSlopeMPerDeg);
    }
    if (const auto step = tracker.correction(fire, kSlopeMPerDeg)) command = step->command;
    run.commands.push_back(command);
    run.times_s.push_back(t);
  }
  return run;
}

TEST(LaunchAimLoop, APointIsMovedFromTheAimItLeftAtToTheAimNow) {
  TrackConfig config = launch_config();
  config.landing_samples = 1;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  // Left at (44, 60), landed 40 m out on 44 deg.
  tracker.add_launched_landing(on_bearing(40.0, 44.0), at(3.0), at(1.0), {44.0, 60.0},
                               kSlopeMPerDeg);
  const auto moved = tracker.launched_landing({45.0, 60.5});
  ASSERT_TRUE(moved);
  // One degree more on joint 1 turns it to 45 deg; half a degree more on
  // joint 2 carries it 1 m farther.
  EXPECT_NEAR((*moved - on_bearing(41.0, 45.0)).norm(), 0.0, 1e-9);
}

TEST(LaunchAimLoop, PointsFromAFarAimAreLeftOut) {
  TrackConfig config = launch_config();
  config.landing_samples = 1;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  tracker.add_launched_landing(on_bearing(40.0), at(3.0), at(1.0), {45.0, 57.0}, kSlopeMPerDeg);
  EXPECT_FALSE(tracker.launched_landing({45.0, 60.0}));
  EXPECT_TRUE(tracker.launched_landing({45.0, 58.5}));
}

TEST(LaunchAimLoop, TheRunUpsWaterBeforeTheSettlingIsIgnored) {
  TrackConfig config = launch_config();
  config.landing_samples = 3;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(3.0));
  // The valve stroking and the pump running up: short water.
  add_points(tracker, 10, 30.0, 2.0, 0.5);
  EXPECT_FALSE(tracker.launched_landing({45.0, 60.0}));
  EXPECT_FALSE(tracker.correction(on_bearing(45.0), kSlopeMPerDeg));
  add_points(tracker, 3, 40.0, 3.0, 1.0);
  const auto landing = tracker.launched_landing({45.0, 60.0});
  ASSERT_TRUE(landing);
  EXPECT_NEAR(landing->norm(), 40.0, 1e-9);
}

TEST(LaunchAimLoop, PointsOlderThanTheWindowDoNotCount) {
  TrackConfig config = launch_config();
  config.landing_samples = 3;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  add_points(tracker, 3, 40.0, 1.0, 0.0);
  EXPECT_TRUE(tracker.launched_landing({45.0, 60.0}));
  // A second later (the window is 1 s) only the newest is left of four.
  tracker.add_launched_landing(on_bearing(40.0), at(2.2), at(0.2), {45.0, 60.0}, kSlopeMPerDeg);
  EXPECT_FALSE(tracker.launched_landing({45.0, 60.0}));
}

TEST(LaunchAimLoop, ConvergesWithoutWaitingForTheFlightAndWithoutOvershoot) {
  // 5 m short at first: joint 2 must rise by 2.5 degrees. Corrections come
  // every 0.5 s while the water flies 2 s; counting the water still in the
  // air as the new aim's would overshoot by several steps.
  AimTracker tracker(launch_config());
  const LoopRun run = run_loop(tracker, LaunchWorld{}, 12.0);
  double highest_deg = 0.0;
  for (const geometry::JointAngles& command : run.commands) {
    highest_deg = std::max(highest_deg, command.theta2_deg);
  }
  EXPECT_NEAR(run.commands.back().theta2_deg, 62.5, 0.02);
  EXPECT_LE(highest_deg, 62.5 + 0.02);
  EXPECT_NEAR(run.commands.back().theta1_deg, 45.0, 1e-6);
  // Within 6 s of the first water seen (2 s): the settled-window loop
  // would have made two corrections by then.
  const auto six_s = static_cast<std::size_t>(std::lround(8.0 / kFrameS));
  EXPECT_NEAR(run.commands[six_s].theta2_deg, 62.5, 0.1);
  EXPECT_GE(tracker.corrections(), 8);
}

TEST(LaunchAimLoop, ASteadyDriftIsFollowedWithoutItsLag) {
  // The pressure falling: the water lands 0.2 m shorter every second.
  LaunchWorld world;
  world.base_range_m = [](double t) { return 40.0 - 0.2 * t; };
  const auto final_error_m = [&](bool follow_drift) {
    TrackConfig config = launch_config();
    config.follow_drift = follow_drift;
    AimTracker tracker(config);
    const LoopRun run = run_loop(tracker, world, 20.0);
    // Where the water leaving now lands (the world's truth), from the fire.
    return (world.landing_of(run.commands.back(), run.times_s.back()) - on_bearing(45.0)).norm();
  };
  const double following_m = final_error_m(true);
  const double lagging_m = final_error_m(false);
  EXPECT_LT(following_m, 0.15);
  // Without it the loop lags by the drift over the flight and the window.
  EXPECT_GT(lagging_m, 0.3);
}

}  // namespace
}  // namespace firetrack::control
