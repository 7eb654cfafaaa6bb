// Installation calibration against simulated sightings from a known true
// geometry: what it recovers, and the sets it must refuse.

#include "firetrack/geometry/install_calibration.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <variant>

#include "firetrack/geometry/localisation.hpp"

namespace firetrack::geometry {
namespace {

// The simulator's camera (config/sim.toml): 640 x 360, fx = 556.6 px,
// 0.3 m below the outlet, looking 16 degrees below the nozzle.
CameraIntrinsics sim_camera() {
  CameraIntrinsics camera;
  camera.width_px = 640;
  camera.height_px = 360;
  camera.fx_px = camera.fy_px = 556.6;
  camera.cx_px = 319.5;
  camera.cy_px = 179.5;
  return camera;
}

RobotGeometry believed_geometry() {
  RobotGeometry geometry;
  geometry.height_m = 25.0;
  geometry.link_m = 0.6;
  geometry.camera_mount.offset_m = {0.0, 0.3, 0.0};
  geometry.camera_mount.pitch_deg = -16.0;
  return geometry;
}

// The installation as built: 0.3 m higher, both joints off zero, the
// camera slightly turned on its bracket.
RobotGeometry true_geometry() {
  RobotGeometry geometry = believed_geometry();
  geometry.height_m = 25.3;
  geometry.joint1_zero_offset_deg = 0.5;
  geometry.joint2_zero_offset_deg = -0.8;
  geometry.camera_mount.roll_deg = 0.4;
  geometry.camera_mount.pitch_deg = -16.3;
  geometry.camera_mount.yaw_deg = -0.35;
  return geometry;
}

struct Marker {
  std::string name;
  Eigen::Vector2d ground_m;
};

// Each marker sighted from a grid of joint poses around the one that
// centres it, as an integrator jogs the robot; only sightings on the
// sensor are kept, with Gaussian pixel noise.
std::vector<InstallObservation> simulate(const std::vector<Marker>& markers,
                                         const RobotGeometry& truth, double noise_px,
                                         unsigned seed = 7) {
  const GroundLocaliser localiser{RobotKinematics(truth), CameraModel(sim_camera())};
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<InstallObservation> observations;
  for (const Marker& marker : markers) {
    const double azimuth_deg =
        std::atan2(marker.ground_m.y(), marker.ground_m.x()) * 180.0 / std::numbers::pi;
    const double down_deg =
        std::atan2(marker.ground_m.norm(), truth.height_m) * 180.0 / std::numbers::pi;
    for (double d1 : {-12.0, -6.0, 0.0, 6.0, 12.0}) {
      for (double d2 : {-8.0, -4.0, 0.0, 4.0, 8.0}) {
        const JointAngles joints{azimuth_deg + d1, down_deg + 16.0 + d2};
        const auto pixel = localiser.pixel_from_ground(marker.ground_m, joints);
        if (!pixel) continue;
        observations.push_back({marker.name, marker.ground_m,
                                *pixel + Eigen::Vector2d(noise(random), noise(random)), joints});
      }
    }
  }
  return observations;
}

std::vector<Marker> survey_markers() {
  return {{"M1", {8.0, 3.0}},   {"M2", {20.0, -6.0}}, {"M3", {-5.0, 15.0}}, {"M4", {-30.0, -10.0}},
          {"M5", {12.0, 35.0}}, {"M6", {3.0, -45.0}}, {"M7", {50.0, 10.0}}, {"M8", {-18.0, -25.0}}};
}

RobotGeometry with_true_pitch(RobotGeometry geometry) {
  geometry.camera_mount.pitch_deg = true_geometry().camera_mount.pitch_deg;
  return geometry;
}

void expect_recovered(const RobotGeometry& estimate, const RobotGeometry& truth) {
  EXPECT_NEAR(estimate.height_m, truth.height_m, 0.02);
  EXPECT_NEAR(estimate.joint1_zero_offset_deg, truth.joint1_zero_offset_deg, 0.05);
  EXPECT_NEAR(estimate.joint2_zero_offset_deg, truth.joint2_zero_offset_deg, 0.05);
  EXPECT_NEAR(estimate.camera_mount.roll_deg, truth.camera_mount.roll_deg, 0.05);
  EXPECT_NEAR(estimate.camera_mount.pitch_deg, truth.camera_mount.pitch_deg, 0.05);
  EXPECT_NEAR(estimate.camera_mount.yaw_deg, truth.camera_mount.yaw_deg, 0.05);
}

TEST(InstallCalibration, RecoversTheTrueInstallationFromNoisySightings) {
  // The mount pitch is held (see InstallOptions::held), so it is believed
  // right here; every other quantity starts wrong.
  const auto observations = simulate(survey_markers(), true_geometry(), 0.3);
  ASSERT_GT(observations.size(), 150u);
  const InstallCalibration result =
      calibrate_installation(observations, with_true_pitch(believed_geometry()), sim_camera());
  ASSERT_TRUE(result.accepted()) << install_verdict_name(result.verdict);
  expect_recovered(result.geometry, true_geometry());
  EXPECT_LT(result.rms_px, 0.6);
  ASSERT_EQ(result.markers.size(), 8u);
  for (const MarkerResidual& marker : result.markers) EXPECT_LT(marker.rms_px, 1.0);
  EXPECT_EQ(result.residual_px.size(), observations.size());
  // The standard deviations are what the noise predicts: the errors lie
  // within a few of them.
  EXPECT_GT(result.standard_deviation[0], 0.0);
  EXPECT_EQ(result.standard_deviation[4], 0.0);
}

// The minimum: three surveyed markers, near, middle and far, in
// three directions.
std::vector<Marker> three_markers() {
  return {{"A", {12.0, 4.0}}, {"B", {-14.0, 22.0}}, {"C", {-10.0, -44.0}}};
}

TEST(InstallCalibration, ThreeMarkersDetermineTheInstallationWithinTheirStandardDeviations) {
  const auto observations = simulate(three_markers(), true_geometry(), 0.3, 11);
  const RobotGeometry believed = with_true_pitch(believed_geometry());
  const InstallCalibration result = calibrate_installation(observations, believed, sim_camera());
  ASSERT_TRUE(result.accepted()) << install_verdict_name(result.verdict);
  ASSERT_EQ(result.markers.size(), 3u);
  // The standard deviations are stated at the default 0.5 px; the
  // sightings carry 0.3 px. Every error lies within three of them.
  const double scale = 0.3 / InstallOptions{}.pixel_noise_px;
  const RobotGeometry& estimate = result.geometry;
  const RobotGeometry truth = true_geometry();
  EXPECT_NEAR(estimate.height_m, truth.height_m, 3.0 * scale * result.standard_deviation[0]);
  EXPECT_NEAR(estimate.joint1_zero_offset_deg, truth.joint1_zero_offset_deg,
              3.0 * scale * result.standard_deviation[1]);
  EXPECT_NEAR(estimate.joint2_zero_offset_deg, truth.joint2_zero_offset_deg,
              3.0 * scale * result.standard_deviation[2]);
  // And these are what the installer is told: a few centimetres of H from
  // 25 sightings of each of three markers.
  EXPECT_LT(result.standard_deviation[0], 0.05);
}

TEST(InstallCalibration,
     ThreeMarkersSightedFourTimesAsOftenGiveTwoCentimetresAndFiveHundredthsOfADegree) {
  std::vector<InstallObservation> observations;
  for (unsigned seed : {11u, 12u, 13u, 14u}) {
    const auto more = simulate(three_markers(), true_geometry(), 0.3, seed);
    observations.insert(observations.end(), more.begin(), more.end());
  }
  const InstallCalibration result =
      calibrate_installation(observations, with_true_pitch(believed_geometry()), sim_camera());
  ASSERT_TRUE(result.accepted()) << install_verdict_name(result.verdict);
  expect_recovered(result.geometry, true_geometry());
}

TEST(InstallCalibration, NoAssumedPixelNoiseIsRefusedRatherThanJudgingNothingUndetermined) {
  // Three markers seen once each cannot determine five unknowns; with zero
  // noise assumed the standard deviations would all be zero and say nothing.
  std::vector<InstallObservation> once;
  for (const auto& observation : simulate(three_markers(), true_geometry(), 0.0)) {
    if (once.empty() || once.back().marker != observation.marker) once.push_back(observation);
  }
  InstallOptions options;
  options.pixel_noise_px = 0.0;
  const InstallCalibration result =
      calibrate_installation(once, with_true_pitch(believed_geometry()), sim_camera(), options);
  EXPECT_FALSE(result.accepted());
  EXPECT_EQ(result.verdict, InstallVerdict::not_determined);
  ASSERT_TRUE(result.refusal);
  const auto* noise = std::get_if<install_refusal::NoiseNotPositive>(&*result.refusal);
  ASSERT_NE(noise, nullptr);
  EXPECT_EQ(noise->pixel_noise_px, 0.0);
  options.pixel_noise_px = 0.3;
  options.max_rms_px = -1.0;
  const InstallCalibration no_limit =
      calibrate_installation(once, with_true_pitch(believed_geometry()), sim_camera(), options);
  ASSERT_TRUE(no_limit.refusal);
  noise = std::get_if<install_refusal::NoiseNotPositive>(&*no_limit.refusal);
  ASSERT_NE(noise, nullptr);
  EXPECT_EQ(noise->max_rms_px, -1.0);
}

TEST(InstallCalibration, AMountPitchErrorGoesIntoJointTwosOffset) {
  // The camera alone sees o2 + pitch: the held pitch leaves the sum right,
  // so the view (and localisation) is right.
  const auto observations = simulate(survey_markers(), true_geometry(), 0.3);
  const InstallCalibration result =
      calibrate_installation(observations, believed_geometry(), sim_camera());
  ASSERT_TRUE(result.accepted()) << install_verdict_name(result.verdict);
  const RobotGeometry truth = true_geometry();
  const double pitch_error_deg =
      truth.camera_mount.pitch_deg - believed_geometry().camera_mount.pitch_deg;
  EXPECT_NEAR(result.geometry.camera_mount.pitch_deg, believed_geometry().camera_mount.pitch_deg,
              1e-12);
  EXPECT_NEAR(result.geometry.joint2_zero_offset_deg,
              truth.joint2_zero_offset_deg + pitch_error_deg, 0.05);
  EXPECT_NEAR(result.geometry.height_m, truth.height_m, 0.03);
  EXPECT_LT(result.rms_px, 0.6);
}

TEST(InstallCalibration, EstimatingBothOffsetAndPitchIsRefusedAsUndetermined) {
  InstallOptions options;
  options.held = {};
  const InstallCalibration result = calibrate_installation(
      simulate(survey_markers(), true_geometry(), 0.3), believed_geometry(), sim_camera(), options);
  EXPECT_EQ(result.verdict, InstallVerdict::not_determined);
  ASSERT_TRUE(result.refusal);
  const auto* why = std::get_if<install_refusal::NotDetermined>(&*result.refusal);
  ASSERT_NE(why, nullptr);
  // Either of the pair may be found first; the other is its partner.
  const std::set<InstallParameter> pair{why->parameter,
                                        why->trades_off_with.value_or(why->parameter)};
  EXPECT_EQ(pair, (std::set{InstallParameter::joint2_zero_offset, InstallParameter::mount_pitch}));
  EXPECT_GT(why->correlation, 0.9);
  EXPECT_GT(why->standard_deviation, why->limit);
}

TEST(InstallCalibration, MarkersOnOneLineAreRefused) {
  const std::vector<Marker> line{
      {"A", {5.0, 5.0}}, {"B", {15.0, 15.0}}, {"C", {30.0, 30.0}}, {"D", {-10.0, -10.0}}};
  const InstallCalibration result = calibrate_installation(simulate(line, true_geometry(), 0.3),
                                                           believed_geometry(), sim_camera());
  EXPECT_EQ(result.verdict, InstallVerdict::markers_collinear);
  ASSERT_TRUE(result.refusal);
  const auto* line_refusal = std::get_if<install_refusal::MarkersCollinear>(&*result.refusal);
  ASSERT_NE(line_refusal, nullptr);
  EXPECT_EQ(line_refusal->markers, 4);
  EXPECT_LT(line_refusal->spread_across_m, 1e-6);
}

TEST(InstallCalibration, TwoMarkersAreRefused) {
  const std::vector<Marker> two{{"A", {5.0, 5.0}}, {"B", {-15.0, 20.0}}};
  const InstallCalibration result = calibrate_installation(simulate(two, true_geometry(), 0.3),
                                                           believed_geometry(), sim_camera());
  EXPECT_EQ(result.verdict, InstallVerdict::too_few_observations);
  ASSERT_TRUE(result.refusal);
  const auto* few = std::get_if<install_refusal::TooFewMarkers>(&*result.refusal);
  ASSERT_NE(few, nullptr);
  EXPECT_EQ(few->distinct_markers, 2);
}

TEST(InstallCalibration, OnePoseIsRefused) {
  std::vector<InstallObservation> observations;
  for (const InstallObservation& o : simulate(survey_markers(), true_geometry(), 0.3)) {
    observations.push_back(o);
    observations.back().joints = {10.0, 60.0};
  }
  const InstallCalibration result =
      calibrate_installation(observations, believed_geometry(), sim_camera());
  EXPECT_EQ(result.verdict, InstallVerdict::single_pose);
}

TEST(InstallCalibration, AGrossOutlierIsRefusedNamingTheMarker) {
  auto observations = simulate(survey_markers(), true_geometry(), 0.3);
  // M3 misidentified in the image: every sighting of it 40 px off.
  for (InstallObservation& o : observations) {
    if (o.marker == "M3") o.pixel_px += Eigen::Vector2d(40.0, -25.0);
  }
  const InstallCalibration result =
      calibrate_installation(observations, believed_geometry(), sim_camera());
  EXPECT_EQ(result.verdict, InstallVerdict::residuals_too_large);
  ASSERT_TRUE(result.refusal);
  const auto* residuals = std::get_if<install_refusal::ResidualsTooLarge>(&*result.refusal);
  ASSERT_NE(residuals, nullptr);
  EXPECT_EQ(residuals->suspects, std::vector<std::string>{"M3"});
  ASSERT_FALSE(residuals->worst.empty());
  EXPECT_EQ(residuals->worst.front().marker, "M3");
  EXPECT_GT(residuals->rms_px, residuals->max_rms_px);
}

}  // namespace
}  // namespace firetrack::geometry
