// The supervisor's parts: debounced inputs, the scan plan, the closed
// loop's correction step.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "firetrack/control/aim_tracker.hpp"
#include "firetrack/control/debounced_input.hpp"
#include "firetrack/control/ground_down.hpp"
#include "firetrack/control/radius_rule.hpp"
#include "firetrack/control/scan_planner.hpp"
#include "firetrack/geometry/angles.hpp"

namespace firetrack::control {
namespace {

hal::Timestamp at(double seconds) { return hal::Timestamp(hal::from_seconds(seconds)); }

TEST(DebouncedInput, AChangeCountsOnlyOnceItHasLastedTheDebounceTime) {
  DebouncedInput alarm({true, 0.2}, false);
  EXPECT_FALSE(alarm.update({false, true}, at(0.0)));
  EXPECT_FALSE(alarm.update({true, true}, at(0.1)));
  EXPECT_FALSE(alarm.update({false, true}, at(0.15)));  // a glitch
  EXPECT_FALSE(alarm.update({true, true}, at(0.2)));
  EXPECT_FALSE(alarm.update({true, true}, at(0.35)));
  EXPECT_TRUE(alarm.update({true, true}, at(0.4)));
  EXPECT_TRUE(alarm.update({false, true}, at(0.5)));
  EXPECT_FALSE(alarm.update({false, true}, at(0.7)));
}

TEST(DebouncedInput, TheActiveLevelIsConfigurable) {
  DebouncedInput active_low({false, 0.0}, false);
  EXPECT_TRUE(active_low.update({false, true}, at(0.0)));
  EXPECT_FALSE(active_low.update({true, true}, at(0.1)));
}

TEST(DebouncedInput, AnUnreadableEStopLineStopsTheRobot) {
  DebouncedInput estop({false, 0.0}, true);
  EXPECT_FALSE(estop.update({true, true}, at(0.0)));  // healthy circuit: high
  EXPECT_TRUE(estop.update({true, false}, at(0.1)));  // line unreadable
  EXPECT_TRUE(estop.update({false, true}, at(0.2)));  // open circuit
}

geometry::GroundLocaliser paper_localiser(double pitch_deg) {
  geometry::RobotGeometry robot;
  robot.height_m = 25.0;
  robot.link_m = 0.6;
  robot.camera_mount.offset_m = {0.0, 0.3, 0.0};
  robot.camera_mount.pitch_deg = pitch_deg;
  geometry::CameraIntrinsics camera;
  camera.width_px = 640;
  camera.height_px = 360;
  camera.fx_px = camera.fy_px = 556.6;
  camera.cx_px = 319.5;
  camera.cy_px = 179.5;
  return geometry::GroundLocaliser(geometry::RobotKinematics(robot), geometry::CameraModel(camera));
}

// The paper's layout's joint limits, with its 65 m monitoring radius.
geometry::AimLimits paper_limits() {
  geometry::AimLimits limits;
  limits.monitoring_radius_m = 65.0;
  return limits;
}

TEST(ScanPlanner, TwoRingsWhenOneFootprintCannotCoverTheRadius) {
  const auto localiser = paper_localiser(-6.0);
  geometry::AimLimits limits = paper_limits();
  limits.joint2_max_deg = 120.0;
  ScanConfig config;
  config.min_range_m = 0.0;
  const auto plan = plan_scan(localiser, limits, config, 25.0);
  ASSERT_TRUE(plan) << plan.error();
  ASSERT_EQ(plan->rings.size(), 2u);
  EXPECT_LE(plan->rings[0].near_range_m, 0.0 + 1e-6);
  EXPECT_GE(plan->rings[1].far_range_m, 65.0);
  // The rings overlap: no ground between them goes unseen.
  EXPECT_LT(plan->rings[1].near_range_m, plan->rings[0].far_range_m);
  EXPECT_GT(plan->rings[1].theta2_joint_deg, plan->rings[0].theta2_joint_deg);
  for (const ScanRing& ring : plan->rings) {
    EXPECT_GT(ring.sweep_speed_dps, 0.0);
    EXPECT_LE(ring.sweep_speed_dps, config.max_speed_dps);
  }
}

TEST(ScanPlanner, OneSweepWhenTheFootprintCoversTheRadius) {
  const auto localiser = paper_localiser(-6.0);
  geometry::AimLimits limits;
  limits.monitoring_radius_m = 15.0;
  const auto plan = plan_scan(localiser, limits, ScanConfig{}, 25.0);
  ASSERT_TRUE(plan) << plan.error();
  EXPECT_EQ(plan->rings.size(), 1u);
}

TEST(ScanPlanner, EveryPointOfARingStaysInViewForTheConfirmationFrames) {
  const auto localiser = paper_localiser(-6.0);
  geometry::AimLimits limits = paper_limits();
  ScanConfig config;
  config.max_speed_dps = 1000.0;  // only the dwell limits the speed
  config.frames_in_view = 14;
  const double fps = 25.0;
  const auto plan = plan_scan(localiser, limits, config, fps);
  ASSERT_TRUE(plan) << plan.error();
  // Sweep joint 1 past a ground point at azimuth 0 at each ring's speed and
  // count the frames that see it: some ring must see it long enough.
  for (double range_m = 0.5; range_m <= limits.monitoring_radius_m; range_m += 1.0) {
    int best_frames = 0;
    for (const ScanRing& ring : plan->rings) {
      int frames_seen = 0;
      for (double theta1 = -120.0; theta1 <= 120.0; theta1 += ring.sweep_speed_dps / fps) {
        if (localiser.pixel_from_ground({range_m, 0.0}, {theta1, ring.theta2_joint_deg})) {
          ++frames_seen;
        }
      }
      best_frames = std::max(best_frames, frames_seen);
    }
    EXPECT_GE(best_frames, config.frames_in_view) << "range " << range_m << " m";
  }
}

// The sweep turns back where the ground at the sector's edge has been in
// view for the dwell: inside the edge where the top speed leaves time to
// spare, beyond it where the dwell sets the speed.
TEST(ScanPlanner, TheSweepTurnsWhereTheSectorsEdgeHasBeenInViewForTheDwell) {
  const auto localiser = paper_localiser(-6.0);
  geometry::AimLimits limits = paper_limits();
  const double fps = 25.0;
  for (const double max_speed_dps : {10.0, 1000.0}) {
    SCOPED_TRACE(max_speed_dps);
    ScanConfig config;
    config.azimuth_min_deg = -90.0;
    config.azimuth_max_deg = 90.0;
    config.max_speed_dps = max_speed_dps;
    config.turns = ScanTurns::at_sector_ends;
    const auto at_ends = plan_scan(localiser, limits, config, fps);
    ASSERT_TRUE(at_ends) << at_ends.error();
    for (const ScanRing& ring : at_ends->rings) {
      EXPECT_EQ(ring.sweep_min_deg, config.azimuth_min_deg)
          << "the paper's sweep turns at the ends";
      EXPECT_EQ(ring.sweep_max_deg, config.azimuth_max_deg);
    }
    config.turns = ScanTurns::after_dwell;
    const auto plan = plan_scan(localiser, limits, config, fps);
    ASSERT_TRUE(plan) << plan.error();
    for (const ScanRing& ring : plan->rings) {
      if (max_speed_dps < 100.0) {
        EXPECT_LT(ring.sweep_max_deg, config.azimuth_max_deg) << "no turn wasted past the edge";
        EXPECT_GT(ring.sweep_min_deg, config.azimuth_min_deg);
      } else {
        EXPECT_GT(ring.sweep_max_deg, config.azimuth_max_deg);
        EXPECT_LT(ring.sweep_min_deg, config.azimuth_min_deg);
      }
    }
    // Ground points on both edges, swept at each ring's speed between its
    // turning points: some ring keeps each in view for the dwell.
    for (const double edge_deg : {config.azimuth_min_deg, config.azimuth_max_deg}) {
      const Eigen::Vector2d along{std::cos(geometry::radians_from_degrees(edge_deg)),
                                  std::sin(geometry::radians_from_degrees(edge_deg))};
      for (double range_m = 0.5; range_m <= limits.monitoring_radius_m; range_m += 1.0) {
        int best_frames = 0;
        for (const ScanRing& ring : plan->rings) {
          int frames_seen = 0;
          for (double theta1 = ring.sweep_min_deg; theta1 <= ring.sweep_max_deg;
               theta1 += ring.sweep_speed_dps / fps) {
            if (localiser.pixel_from_ground(range_m * along, {theta1, ring.theta2_joint_deg})) {
              ++frames_seen;
            }
          }
          best_frames = std::max(best_frames, frames_seen);
        }
        EXPECT_GE(best_frames, config.frames_in_view)
            << "edge " << edge_deg << " deg, range " << range_m << " m";
      }
    }
  }
}

// A sector narrower than the view less the dwell's turn is still swept end
// to end: a stop at its middle would see its edges for a frame only.
TEST(ScanPlanner, ANarrowSectorIsSweptFromEndToEnd) {
  const auto localiser = paper_localiser(-6.0);
  geometry::AimLimits limits = paper_limits();
  ScanConfig config;
  config.azimuth_min_deg = 40.0;
  config.azimuth_max_deg = 50.0;
  config.max_speed_dps = 5.0;
  config.turns = ScanTurns::after_dwell;
  const auto plan = plan_scan(localiser, limits, config, 25.0);
  ASSERT_TRUE(plan) << plan.error();
  for (const ScanRing& ring : plan->rings) {
    EXPECT_EQ(ring.sweep_min_deg, 40.0);
    EXPECT_EQ(ring.sweep_max_deg, 50.0);
  }
}

TEST(ScanPlanner, OuterFirstSweepsTheRingsFromTheOutside) {
  const auto localiser = paper_localiser(-6.0);
  geometry::AimLimits limits = paper_limits();
  ScanConfig config;
  config.order = ScanOrder::inner_first;
  const auto inner = plan_scan(localiser, limits, config, 25.0);
  config.order = ScanOrder::outer_first;
  const auto outer = plan_scan(localiser, limits, config, 25.0);
  ASSERT_TRUE(inner && outer);
  ASSERT_GT(outer->rings.size(), 1U);
  for (std::size_t turn = 0; turn < outer->rings.size(); ++turn) {
    EXPECT_EQ(inner->ring_in_turn(turn).theta2_joint_deg, inner->rings[turn].theta2_joint_deg);
    EXPECT_EQ(outer->ring_in_turn(turn).theta2_joint_deg,
              outer->rings[outer->rings.size() - 1 - turn].theta2_joint_deg);
  }
}

TEST(ScanPlanner, AnEmptySectorOrAnUnreachableRadiusIsAnError) {
  const auto localiser = paper_localiser(-6.0);
  geometry::AimLimits limits = paper_limits();
  ScanConfig config;
  config.azimuth_min_deg = 10.0;
  config.azimuth_max_deg = 10.0;
  EXPECT_FALSE(plan_scan(localiser, limits, config, 25.0));
  limits.joint2_max_deg = 20.0;  // the camera cannot look far enough out
  EXPECT_FALSE(plan_scan(localiser, limits, ScanConfig{}, 25.0));
}

TEST(AimTracker, NoCorrectionBeforeTheLandingPointHasSettled) {
  TrackConfig config;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(2.0));
  for (int i = 0; i < 10; ++i) tracker.add_landing({30.0, 30.0}, at(1.0 + 0.04 * i));
  EXPECT_FALSE(tracker.settled_landing());
  EXPECT_FALSE(tracker.correction({35.0, 35.0}, 1.0));
}

TEST(AimTracker, CorrectsTowardTheFireWithAGainBelowOneAndWithinLimits) {
  TrackConfig config;
  config.gain = 0.5;
  config.max_step_deg = 10.0;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  for (int i = 0; i < config.landing_samples; ++i) tracker.add_landing({30.0, 30.0}, at(1.0));
  // The water lands 7.07 m short along the bearing: raise the elevation by
  // half of 7.07 / 2 m per degree.
  const auto step = tracker.correction({35.0, 35.0}, 2.0);
  ASSERT_TRUE(step);
  EXPECT_NEAR(step->error_m.norm(), std::hypot(5.0, 5.0), 1e-9);
  EXPECT_NEAR(step->command.theta2_deg, 60.0 + 0.5 * std::hypot(5.0, 5.0) / 2.0, 1e-6);
  EXPECT_NEAR(step->command.theta1_deg, 45.0, 1e-6);
  // The next correction waits for fresh, settled points.
  tracker.aim_changed(at(1.0), 2.0);
  EXPECT_FALSE(tracker.correction({35.0, 35.0}, 2.0));
}

TEST(AimTracker, TheTotalCorrectionIsBounded) {
  TrackConfig config;
  config.gain = 1.0;
  config.max_step_deg = 2.0;
  config.max_total_correction_deg = 3.0;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < config.landing_samples; ++i) {
      tracker.add_landing({10.0, 10.0}, at(10.0 * round + 1.0));
    }
    const auto step = tracker.correction({35.0, 35.0}, 1.0);
    ASSERT_TRUE(step);
    EXPECT_LE(step->command.theta2_deg - 60.0, 3.0 + 1e-9);
    tracker.aim_changed(at(10.0 * round + 1.0), 0.0);
  }
  EXPECT_NEAR(tracker.command().theta2_deg, 63.0, 1e-9);
}

TEST(AimTracker, ScatteredLandingPointsAreNotSettled) {
  TrackConfig config;
  config.max_landing_spread_m = 0.5;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  for (int i = 0; i < config.landing_samples; ++i) {
    tracker.add_landing({30.0 + 3.0 * (i % 2), 30.0}, at(1.0));
  }
  EXPECT_FALSE(tracker.settled_landing());
}

TEST(AimTracker, WithinTheDeadbandNothingMoves) {
  TrackConfig config;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  for (int i = 0; i < config.landing_samples; ++i) tracker.add_landing({35.05, 35.0}, at(1.0));
  EXPECT_FALSE(tracker.correction({35.0, 35.0}, 1.0));
}

// Windows of settled landing points every 3 s at a fixed aim, landing at
// `landing(t)`, the model putting the water at (30, 30) all along.
template <typename Landing>
std::vector<AimStep> drifting_windows(AimTracker& tracker, int windows, Landing landing) {
  std::vector<AimStep> steps;
  const Eigen::Vector2d predicted(30.0, 30.0);
  for (int window = 0; window < windows; ++window) {
    const double t0 = 1.0 + 3.0 * window;
    for (int i = 0; i < 5; ++i) tracker.add_landing(landing(t0 + 0.04 * i), at(t0 + 0.04 * i));
    // A steep range slope keeps each step far below the aim-change gate.
    const auto step =
        tracker.correction({35.0, 35.0}, 500.0, DriftReference{predicted, at(t0 + 0.2), 2.0});
    EXPECT_TRUE(step) << window;
    if (step) steps.push_back(*step);
    tracker.aim_changed(at(t0 + 0.2), 0.0);
  }
  return steps;
}

TEST(AimTracker, ASteadyDriftOfTheWaterIsMeasuredAndLedFor) {
  TrackConfig config;
  config.deadband_m = 0.0;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  const Eigen::Vector2d drift(-0.15, -0.1);  // the pressure falling: the water lands shorter
  const auto steps = drifting_windows(tracker, 6, [&](double t) {
    return Eigen::Vector2d(Eigen::Vector2d(30.0, 30.0) + drift * t);
  });
  ASSERT_EQ(steps.size(), 6u);
  // Too few windows to tell a drift at first; then it is found.
  EXPECT_EQ(steps[0].drift_mps.norm(), 0.0);
  EXPECT_LT((steps.back().drift_mps - drift).norm(), 0.01);
  // The error it corrects is where the water will be when the next shot is
  // measured: the last window's landing plus the drift over the lead.
  const double seen_s = 1.0 + 3.0 * 5 + 0.08;
  const Eigen::Vector2d last_landing = Eigen::Vector2d(30.0, 30.0) + drift * seen_s;
  const double lead_s = 0.12 + 2.0;
  EXPECT_LT(
      (steps.back().error_m - (Eigen::Vector2d(35.0, 35.0) - last_landing - drift * lead_s)).norm(),
      0.03);
}

TEST(AimTracker, ScatterWithoutADriftIsNotFollowed) {
  TrackConfig config;
  config.deadband_m = 0.0;
  AimTracker tracker(config);
  tracker.start({45.0, 60.0}, at(0.0));
  std::mt19937 random(7);
  std::uniform_real_distribution<double> scatter(-0.2, 0.2);
  // Each window's points scattered alike, so that its median wanders too.
  const auto steps = drifting_windows(tracker, 8, [&](double) {
    return Eigen::Vector2d(30.0 + scatter(random), 30.0 + scatter(random));
  });
  for (const AimStep& step : steps) EXPECT_EQ(step.drift_mps.norm(), 0.0);
}

// A fire on the radius, seen from 25 m up: half a degree of line of sight
// moves it 1.69 m along the ground there (0.5 deg x (25^2 + 65^2) / 25), so
// a 1.2 m fire localised 66.2 m out counts as inside; one localised 68 m
// out, or a point 66.8 m out, does not. Below the robot the same half
// degree is a quarter of a metre.
TEST(RadiusRule, AFireLocalisedJustBeyondTheRadiusByTheSightErrorThereIsInside) {
  EXPECT_NEAR(range_error_from_sight_m(25.0, 65.0, 0.5), 1.6930, 1e-3);
  EXPECT_NEAR(range_error_from_sight_m(25.0, 10.0, 0.5), 0.2531, 1e-3);
  EXPECT_TRUE(inside_monitoring_radius(66.2, 0.5, 65.0, 25.0, 0.5));
  EXPECT_FALSE(inside_monitoring_radius(66.2, 0.5, 65.0, 25.0, 0.0));
  EXPECT_FALSE(inside_monitoring_radius(68.0, 0.5, 65.0, 25.0, 0.5));
  EXPECT_FALSE(inside_monitoring_radius(66.8, 0.0, 65.0, 25.0, 0.5));
  EXPECT_TRUE(inside_monitoring_radius(64.0, 0.0, 65.0, 25.0, 0.0));
  EXPECT_FALSE(inside_monitoring_radius(std::nan(""), 0.5, 65.0, 25.0, 0.5));
}

TEST(ControlConfig, TheDefaultsAreValidAndBadValuesAreNamed) {
  EXPECT_TRUE(validate(ControlConfig{}).empty());
  ControlConfig config;
  config.track.gain = 1.5;
  config.faults.camera_stall_s = 0.0;
  const auto problems = validate(config);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("track.gain"), std::string::npos);
  EXPECT_NE(problems[1].find("faults.camera_stall_s"), std::string::npos);
}

// The way down in the image, from the camera's pose: looking nearly
// straight down it points at the nadir's image point from every pixel (a
// flame stands out radially from there); looking out at a slant it is about
// the image's own down at the image's centre.
geometry::GroundLocaliser roof_localiser() {
  geometry::RobotGeometry robot;
  robot.height_m = 25.0;
  robot.link_m = 0.6;
  geometry::CameraIntrinsics in;
  in.fx_px = 1111.0;
  in.fy_px = 1111.0;
  in.cx_px = 639.5;
  in.cy_px = 359.5;
  in.width_px = 1280;
  in.height_px = 720;
  return {geometry::RobotKinematics(robot), geometry::CameraModel(in)};
}

TEST(GroundDown, LookingDownItPointsAtTheNadirsImagePoint) {
  const geometry::GroundLocaliser localiser = roof_localiser();
  const geometry::JointAngles joints{30.0, 5.0};
  const Eigen::Vector3d camera_m = localiser.kinematics().ground_from_camera(joints).translation();
  const auto nadir = localiser.pixel_from_ground(camera_m.head<2>(), joints);
  ASSERT_TRUE(nadir.has_value());
  const GroundDown down(localiser, joints);
  for (const cv::Point2d pixel : {cv::Point2d(100.0, 100.0), cv::Point2d(1180.0, 360.0),
                                  cv::Point2d(640.0, 700.0), cv::Point2d(300.0, 650.0)}) {
    const auto way = down.at(pixel);
    ASSERT_TRUE(way.has_value());
    const cv::Point2d toward_nadir = cv::Point2d(nadir->x(), nadir->y()) - pixel;
    const double cosine = way->dot(toward_nadir) / (cv::norm(*way) * cv::norm(toward_nadir));
    EXPECT_GT(cosine, std::cos(0.5 * M_PI / 180.0)) << pixel;
  }
}

TEST(GroundDown, AtASlantItIsAboutTheImagesDownAtTheCentre) {
  const geometry::GroundLocaliser localiser = roof_localiser();
  const GroundDown down(localiser, {-40.0, 60.0});
  const auto way = down.at({639.5, 359.5});
  ASSERT_TRUE(way.has_value());
  EXPECT_GT(way->y / cv::norm(*way), std::cos(1.0 * M_PI / 180.0));
  // Above the horizon there is no ground: no way down known.
  const GroundDown level(localiser, {0.0, 89.0});
  EXPECT_FALSE(level.at({639.5, 0.0}).has_value());
}

}  // namespace
}  // namespace firetrack::control
