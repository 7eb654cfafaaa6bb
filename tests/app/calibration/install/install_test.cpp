// The survey file as an integrator writes it, and each refusal phrased so
// that it says what is wrong and what to do.

#include "firetrack/app/calibration/install.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "firetrack/config/config_error.hpp"

namespace firetrack::app {
namespace {

using testing::HasSubstr;
using testing::Not;
namespace refusal = geometry::install_refusal;

constexpr const char* kTwoSightings = R"([[observation]]
marker = "M1"
x_m = 8.0
y_m = 3.0
u_px = 320.5
v_px = 180.0
theta1_deg = 20.0
theta2_deg = 35.0

[[observation]]
marker = "M2"
x_m = 20.0
y_m = -6.0
u_px = 300.0
v_px = 150.0
theta1_deg = -16.0
theta2_deg = 56.0
)";

TEST(InstallObservations, AreReadInFileOrderWithEveryField) {
  const auto observations = parse_install_observations(kTwoSightings, "survey.toml");
  ASSERT_EQ(observations.size(), 2u);
  EXPECT_EQ(observations[0].marker, "M1");
  EXPECT_EQ(observations[0].ground_m, Eigen::Vector2d(8.0, 3.0));
  EXPECT_EQ(observations[0].pixel_px, Eigen::Vector2d(320.5, 180.0));
  EXPECT_EQ(observations[1].joints.theta1_deg, -16.0);
  EXPECT_EQ(observations[1].joints.theta2_deg, 56.0);
}

std::string error_of(const std::string& text) {
  try {
    parse_install_observations(text, "survey.toml");
  } catch (const config::ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(InstallObservations, ProblemsNameTheFileTheLineAndTheKey) {
  std::string missing = kTwoSightings;
  missing.replace(missing.find("u_px = 300.0\n"), 13, "");
  const std::string missing_error = error_of(missing);
  EXPECT_THAT(missing_error, HasSubstr("survey.toml:"));
  EXPECT_THAT(missing_error, HasSubstr("u_px"));

  std::string unknown = kTwoSightings;
  unknown += "pixel_u = 3.0\n";
  EXPECT_THAT(error_of(unknown), HasSubstr("pixel_u"));

  EXPECT_THAT(error_of("title = \"survey\"\n"), HasSubstr("no [[observation]] entries"));
  EXPECT_THAT(error_of("[[observation]]\nmarker = \"M1\"\nx_m = 1e9\n"), HasSubstr("x_m"));
}

TEST(InstallRefusalWords, SayWhatIsMissingAndWhatToDo) {
  EXPECT_THAT(describe(refusal::TooFewMarkers{2}), HasSubstr("only 2 distinct marker(s)"));
  EXPECT_THAT(describe(refusal::TooFewResiduals{2, 5}),
              HasSubstr("2 observations give 4 residuals for 5 unknowns"));
  EXPECT_THAT(describe(refusal::MarkersCollinear{4, 0.01}),
              HasSubstr("survey markers off the line"));
  EXPECT_THAT(describe(refusal::SinglePose{}), HasSubstr("several theta1 and theta2"));
  EXPECT_THAT(describe(refusal::NoiseNotPositive{0.0, 3.0}), HasSubstr("must be positive"));
  EXPECT_THAT(describe(refusal::MarkerBehindCamera{"M4", {12.5, 80.0}}),
              HasSubstr("marker M4 lies behind the camera at theta1 12.5 deg, theta2 80 deg"));
  EXPECT_THAT(describe(refusal::DidNotConverge{100}), HasSubstr("100 iterations"));
}

TEST(InstallRefusalWords, AnUndeterminedParameterNamesItsUnitLimitAndPartner) {
  refusal::NotDetermined height;
  height.parameter = geometry::InstallParameter::height;
  height.pixel_noise_px = 0.5;
  height.standard_deviation = 0.21;
  height.limit = 0.05;
  const std::string height_text = describe(height);
  EXPECT_THAT(height_text, HasSubstr("height_m cannot be determined"));
  EXPECT_THAT(height_text, HasSubstr("would be 0.21 m (limit 0.05 m)"));
  EXPECT_THAT(height_text, Not(HasSubstr("trades off")));

  refusal::NotDetermined pitch;
  pitch.parameter = geometry::InstallParameter::mount_pitch;
  pitch.pixel_noise_px = 0.5;
  pitch.standard_deviation = std::numeric_limits<double>::infinity();
  pitch.limit = 0.1;
  pitch.trades_off_with = geometry::InstallParameter::joint2_zero_offset;
  pitch.correlation = 0.999;
  const std::string pitch_text = describe(pitch);
  EXPECT_THAT(pitch_text, HasSubstr("would be unbounded (limit 0.1 deg)"));
  EXPECT_THAT(pitch_text,
              HasSubstr("trades off against joint2_zero_offset_deg (correlation 0.999)"));
}

TEST(InstallRefusalWords, LargeResidualsNameTheSuspectOrElseTheWorstMarkers) {
  refusal::ResidualsTooLarge residuals;
  residuals.rms_px = 9.5;
  residuals.max_rms_px = 3.0;
  residuals.worst = {{"M3", {}, 25, 30.2, 41.0}, {"M7", {}, 25, 3.4, 5.0}};
  const std::string worst_text = describe(residuals);
  EXPECT_THAT(worst_text, HasSubstr("RMS residual 9.5 px exceeds 3 px"));
  EXPECT_THAT(worst_text, HasSubstr("worst markers: M3 30.2 px, M7 3.4 px"));

  residuals.suspects = {"M3"};
  const std::string suspect_text = describe(residuals);
  EXPECT_THAT(suspect_text,
              HasSubstr("without marker M3 the rest fit within 3 px RMS: suspect it"));
  EXPECT_THAT(suspect_text, Not(HasSubstr("M7")));
}

TEST(InstallFragment, CarriesTheEstimateToFourDecimals) {
  geometry::RobotGeometry robot;
  robot.height_m = 25.31234;
  robot.joint1_zero_offset_deg = 0.5;
  robot.joint2_zero_offset_deg = -1.1;
  robot.camera_mount.roll_deg = 0.4;
  robot.camera_mount.pitch_deg = -16.0;
  robot.camera_mount.yaw_deg = -0.35;
  const std::string fragment = install_config_fragment(robot);
  EXPECT_THAT(fragment, HasSubstr("[robot]\nheight_m = 25.3123\n"));
  EXPECT_THAT(fragment, HasSubstr("joint2_zero_offset_deg = -1.1000\n"));
  EXPECT_THAT(fragment, HasSubstr("mount_rotation_deg = [0.4000, -16.0000, -0.3500]"));
}

}  // namespace
}  // namespace firetrack::app
