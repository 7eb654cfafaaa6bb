// Configuration loading: the example files load, and every kind of mistake
// gives one error line naming the file, the line and the key.

#include "firetrack/app/config/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "firetrack/app/wiring/geometry_model.hpp"
#include "firetrack/config/config_error.hpp"

namespace {

using firetrack::app::FiretrackConfig;
using firetrack::app::GeometryModel;
using firetrack::app::load_config;
using firetrack::app::parse_config;
using firetrack::config::ConfigError;
using testing::HasSubstr;
using testing::Not;

// A complete, valid configuration; line numbers below refer to it.
const std::string kValid = R"([robot]
height_m = 25.0
link_m = 0.6
monitoring_radius_m = 60.0

[camera]
width_px = 1280
height_px = 720
focal_length_m = 0.004
linear_resolution_ppi = 7055.6

[compensation]
slopes = [0.5, 0.1, 0.3, 1.2]

[jet]
pressure_mpa = 0.8
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The message of the ConfigError that parsing `text` throws, or a failure.
std::string error_of(const std::string& text) {
  try {
    parse_config(text, "site.toml");
  } catch (const ConfigError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

TEST(ConfigLoading, ValidTextLoadsWithDocumentedDefaults) {
  const FiretrackConfig config = parse_config(kValid, "site.toml");
  EXPECT_DOUBLE_EQ(config.robot.height_m, 25.0);
  EXPECT_DOUBLE_EQ(config.robot.link_m, 0.6);
  EXPECT_DOUBLE_EQ(config.limits.monitoring_radius_m, 60.0);
  EXPECT_DOUBLE_EQ(config.limits.joint2_max_deg, 120.0);
  EXPECT_EQ(config.compensation_breakpoints_deg, (std::vector<double>{35, 50, 55, 60, 65}));
  EXPECT_DOUBLE_EQ(config.jet.nozzle_velocity_coefficient, 0.97);
  // Paper form: fx = f / (0.0254 / P).
  EXPECT_NEAR(config.camera.fx_px, 0.004 / (0.0254 / 7055.6), 1e-9);
  EXPECT_DOUBLE_EQ(config.camera.cx_px, 639.5);
  EXPECT_EQ(config.source, "site.toml");
}

TEST(ConfigLoading, IntegersAreAcceptedForRealNumbers) {
  const FiretrackConfig config =
      parse_config(replaced(kValid, "height_m = 25.0", "height_m = 25"), "s");
  EXPECT_DOUBLE_EQ(config.robot.height_m, 25.0);
}

TEST(ConfigLoading, ExampleConfigsLoadAndBuildAGeometryModel) {
  for (const char* name : {"config/firetrack.toml", "config/sim.toml"}) {
    const std::filesystem::path path = std::filesystem::path(FIRETRACK_SOURCE_DIR) / name;
    const FiretrackConfig config = load_config(path);
    const GeometryModel model(config);
    EXPECT_GT(model.camera.horizontal_fov_deg(), 30.0) << name;
    // The paper's farthest test point is served by the simulated layout.
    if (std::string(name) == "config/sim.toml") {
      EXPECT_TRUE(model.aim_solver.aim({45.0, 45.0}).reachable());
    }
  }
}

TEST(ConfigErrors, UnknownKeyNamesFileLineAndKey) {
  const std::string message =
      error_of(replaced(kValid, "link_m = 0.6", "link_m = 0.6\nlink_mm = 600"));
  EXPECT_THAT(message, HasSubstr("site.toml:4: robot.link_mm: unknown key"));
}

TEST(ConfigErrors, UnknownTableIsReported) {
  const std::string message = error_of(kValid + "\n[robto]\nheight_m = 3\n");
  EXPECT_THAT(message, HasSubstr("site.toml:18: robto: unknown table"));
}

TEST(ConfigErrors, WrongTypeIsReported) {
  const std::string message = error_of(replaced(kValid, "height_m = 25.0", "height_m = \"25\""));
  EXPECT_THAT(message, HasSubstr("site.toml:2: robot.height_m: must be a number, not a string"));
}

TEST(ConfigErrors, FractionalImageSizeIsReported) {
  const std::string message = error_of(replaced(kValid, "width_px = 1280", "width_px = 1280.5"));
  EXPECT_THAT(message, HasSubstr("site.toml:7: camera.width_px: must be a whole number"));
}

TEST(ConfigErrors, MissingRequiredKeyPointsAtItsTable) {
  const std::string message = error_of(replaced(kValid, "height_m = 25.0\n", ""));
  EXPECT_THAT(message, HasSubstr("site.toml:1: robot.height_m: required key is missing"));
}

TEST(ConfigErrors, MissingRequiredTableIsReported) {
  const std::string message = error_of(replaced(kValid, "[jet]\npressure_mpa = 0.8\n", ""));
  EXPECT_THAT(message, HasSubstr("site.toml:1: jet: required table is missing"));
}

TEST(ConfigErrors, OutOfRangeValueSaysTheRangeAndTheValue) {
  const std::string message = error_of(replaced(kValid, "height_m = 25.0", "height_m = -3"));
  EXPECT_THAT(message, HasSubstr("site.toml:2: robot.height_m: must be greater than 0"));
  EXPECT_THAT(message, HasSubstr("(got -3)"));
}

TEST(ConfigErrors, NonFiniteValuesAreRejected) {
  EXPECT_THAT(error_of(replaced(kValid, "height_m = 25.0", "height_m = nan")),
              HasSubstr("robot.height_m: must be a finite number"));
  EXPECT_THAT(error_of(replaced(kValid, "pressure_mpa = 0.8", "pressure_mpa = inf")),
              HasSubstr("site.toml:16: jet.pressure_mpa: must be a finite number"));
  EXPECT_THAT(error_of(replaced(kValid, "[0.5, 0.1, 0.3, 1.2]", "[0.5, -inf, 0.3, 1.2]")),
              HasSubstr("site.toml:13: compensation.slopes: element 2 must be a finite number"));
}

TEST(ConfigErrors, EveryProblemIsListedAtOnce) {
  std::string text = replaced(kValid, "height_m = 25.0", "height_m = -3");
  text = replaced(text, "pressure_mpa = 0.8", "pressure_mpa = \"high\"");
  try {
    parse_config(text, "site.toml");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    ASSERT_EQ(error.issues().size(), 2u);
    EXPECT_EQ(error.issues()[0].key, "robot.height_m");
    EXPECT_EQ(error.issues()[1].key, "jet.pressure_mpa");
    EXPECT_EQ(error.issues()[1].line, 16);
  }
}

TEST(ConfigErrors, SyntaxErrorNamesTheLine) {
  const std::string message = error_of(replaced(kValid, "link_m = 0.6", "link_m = = 0.6"));
  EXPECT_THAT(message, HasSubstr("site.toml:3: syntax error"));
}

TEST(ConfigErrors, MissingFileIsReported) {
  try {
    load_config("/nonexistent/firetrack.toml");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("/nonexistent/firetrack.toml: the file does not exist"));
  }
}

TEST(ConfigErrors, DirectoryInsteadOfFileIsReported) {
  try {
    load_config(FIRETRACK_SOURCE_DIR);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("the file cannot be read"));
  }
}

TEST(ConfigErrors, BothCameraFormsAtOnceAreRefused) {
  const std::string message = error_of(
      replaced(kValid, "focal_length_m = 0.004", "focal_length_m = 0.004\nfx_px = 1111.0"));
  EXPECT_THAT(message,
              HasSubstr("site.toml:6: camera: give the camera either in the paper's form"));
}

TEST(ConfigErrors, CameraWithoutFocalLengthIsRefused) {
  std::string text = replaced(kValid, "focal_length_m = 0.004\n", "");
  text = replaced(text, "linear_resolution_ppi = 7055.6\n", "");
  EXPECT_THAT(error_of(text), HasSubstr("camera: the camera's focal length is missing"));
}

TEST(ConfigErrors, OpenCvFormNeedsEveryIntrinsic) {
  const std::string text =
      replaced(kValid, "focal_length_m = 0.004\nlinear_resolution_ppi = 7055.6",
               "fx_px = 1100.0\nfy_px = 1100.0\ncx_px = 640.0\ndistortion = [0.1, 0.0, 0.0]");
  const std::string message = error_of(text);
  EXPECT_THAT(message, HasSubstr("camera.cy_px: required key is missing"));
  EXPECT_THAT(message, HasSubstr("camera.distortion: must have exactly 5 numbers (got 3)"));
}

TEST(ConfigErrors, SlopeCountMustMatchBreakpoints) {
  const std::string message = error_of(replaced(kValid, "[0.5, 0.1, 0.3, 1.2]", "[0.5, 0.1, 0.3]"));
  EXPECT_THAT(
      message,
      HasSubstr("site.toml:13: compensation.slopes: needs one slope fewer than breakpoints"));
}

TEST(ConfigErrors, BreakpointsMustIncrease) {
  const std::string message = error_of(
      replaced(kValid, "slopes = ", "breakpoints_deg = [35.0, 50.0, 50.0, 60.0, 65.0]\nslopes = "));
  EXPECT_THAT(
      message,
      HasSubstr("site.toml:13: compensation.breakpoints_deg: breakpoints must increase strictly"));
}

TEST(ConfigErrors, JointLimitsMustBeOrdered) {
  const std::string message = error_of(replaced(
      kValid, "link_m = 0.6", "link_m = 0.6\njoint2_min_deg = 50.0\njoint2_max_deg = 40.0"));
  EXPECT_THAT(message,
              HasSubstr("site.toml:5: robot.joint2_max_deg: must be greater than joint2_min_deg"));
}

TEST(ConfigErrors, LinkLongerThanHeightIsRefused) {
  const std::string message = error_of(replaced(kValid, "height_m = 25.0", "height_m = 0.5"));
  EXPECT_THAT(message, HasSubstr("robot.link_m: must be shorter than height_m"));
}

TEST(ConfigErrors, TableGivenAsValueIsReported) {
  const std::string message = error_of("robot = 3\n" + replaced(kValid, "[robot]\n", "[robot2]\n"));
  EXPECT_THAT(message, HasSubstr("site.toml:1: robot: must be a table, not an integer"));
}

}  // namespace

namespace {

TEST(VisionConfig, DefaultsWhenAbsentAndOverridesWhenGiven) {
  const FiretrackConfig defaults = parse_config(kValid, "site.toml");
  EXPECT_EQ(defaults.vision.tracker.confirm_hits, 5);
  EXPECT_EQ(defaults.vision.tracker.window_frames, 7);
  const FiretrackConfig tuned =
      parse_config(kValid +
                       "\n[vision.tracker]\nconfirm_hits = 4\nrequire_flicker = "
                       "false\n[vision.jet]\nend_threshold = 55.0\n",
                   "site.toml");
  EXPECT_EQ(tuned.vision.tracker.confirm_hits, 4);
  EXPECT_FALSE(tuned.vision.tracker.require_flicker);
  EXPECT_DOUBLE_EQ(tuned.vision.jet.end_threshold, 55.0);
}

TEST(VisionConfig, TheSplashChecksCanBeTunedOnSite) {
  const FiretrackConfig tuned = parse_config(kValid + R"(
[vision.jet]
max_splash_radius_px_at_720p = 60.0
min_splash_coverage = 0.3
min_confidence = 0.6
)",
                                             "site.toml");
  EXPECT_EQ(tuned.vision.jet.max_splash_radius_px_at_720p, 60.0);
  EXPECT_EQ(tuned.vision.jet.min_splash_coverage, 0.3);
  EXPECT_EQ(tuned.vision.jet.min_confidence, 0.6);
  const std::string message = error_of(kValid + R"(
[vision.jet]
min_stream_share = 0.5
max_stream_share = 0.2
)");
  EXPECT_THAT(message, HasSubstr("site.toml:20: vision.jet.max_stream_share: must be greater than "
                                 "min_stream_share"));
}

TEST(VisionConfig, SingleFrameConfirmationIsRefused) {
  const std::string message = error_of(kValid + "\n[vision.tracker]\nconfirm_hits = 1\n");
  EXPECT_THAT(message, HasSubstr("site.toml:19: vision.tracker.confirm_hits: must be at least 2"));
}

TEST(VisionConfig, UnknownVisionKeyIsReported) {
  const std::string message = error_of(kValid + "\n[vision.flame]\nthreshold = 3\n");
  EXPECT_THAT(message, HasSubstr("site.toml:19: vision.flame.threshold: unknown key"));
}

}  // namespace

// Text appended to kValid starts at line 17 (its last line plus one).
TEST(ControlConfig, DefaultsWhenAbsent) {
  const auto config = parse_config(kValid, "site.toml");
  const firetrack::control::ControlConfig defaults;
  EXPECT_EQ(config.control.fire_alarm.active_high, defaults.fire_alarm.active_high);
  EXPECT_EQ(config.control.track.gain, defaults.track.gain);
  EXPECT_EQ(config.control.scan.azimuth_min_deg, -180.0);
  EXPECT_EQ(config.control.locate.choice, firetrack::control::FireChoice::largest_first);
}

TEST(ControlConfig, EveryTableIsRead) {
  const auto config = parse_config(kValid + R"(
[control]
frame_rate_hz = 30.0
[control.fire_alarm]
active_high = false
debounce_s = 0.5
[control.estop]
debounce_s = 0.01
[control.outputs]
valve_active_high = false
[control.scan]
azimuth_min_deg = -90.0
azimuth_max_deg = 120.0
[control.locate]
choice = "nearest_first"
[control.compensate]
use_pump = false
[control.track]
gain = 0.5
ir_check_period_s = 2
[control.soak]
soak_s = 30.0
[control.faults]
flow_loss_s = 0.2
)",
                                   "site.toml");
  const firetrack::control::ControlConfig& control = config.control;
  EXPECT_EQ(control.frame_rate_hz, 30.0);
  EXPECT_FALSE(control.fire_alarm.active_high);
  EXPECT_EQ(control.fire_alarm.debounce_s, 0.5);
  EXPECT_EQ(control.estop.debounce_s, 0.01);
  EXPECT_FALSE(control.estop.active_high);  // the fail-safe default kept
  EXPECT_FALSE(control.valve_active_high);
  EXPECT_EQ(control.scan.azimuth_min_deg, -90.0);
  EXPECT_EQ(control.scan.azimuth_max_deg, 120.0);
  EXPECT_EQ(control.locate.choice, firetrack::control::FireChoice::nearest_first);
  EXPECT_FALSE(control.compensate.use_pump);
  EXPECT_EQ(control.track.gain, 0.5);
  EXPECT_EQ(control.track.ir_check_period_s, 2.0);
  EXPECT_EQ(control.soak.soak_s, 30.0);
  EXPECT_EQ(control.faults.flow_loss_s, 0.2);
}

TEST(ControlConfig, BadValuesNameTheirLineAndKey) {
  const std::string message = error_of(kValid + R"(
[control.track]
gain = 1.5
speed = 3
[control.locate]
choice = "biggest"
)");
  EXPECT_THAT(message, HasSubstr("site.toml:19: control.track.gain: must be"));
  EXPECT_THAT(message, HasSubstr("site.toml:20: control.track.speed: unknown key"));
  EXPECT_THAT(message, HasSubstr("site.toml:22: control.locate.choice: must be one of"));
}

TEST(ControlConfig, SafeStatesAndTheIncidentsEndAreRead) {
  const auto config = parse_config(kValid + R"(
[control.faults]
fail_operational_max_s = 30
[control.faults.safe_state]
camera_stall = "keep_water"
estop = "stop_and_disable"
[control.incident]
on_alarm_cleared = "finish"
after_fires_out = "idle"
)",
                                   "site.toml");
  using firetrack::control::SafeState;
  using firetrack::control::TransitionReason;
  const firetrack::control::ControlConfig& control = config.control;
  EXPECT_EQ(control.faults.fail_operational_max_s, 30.0);
  EXPECT_EQ(safe_state_for(control.faults, TransitionReason::camera_stall), SafeState::keep_water);
  EXPECT_EQ(safe_state_for(control.faults, TransitionReason::estop), SafeState::stop_and_disable);
  EXPECT_EQ(safe_state_for(control.faults, TransitionReason::flow_lost), SafeState::stop);
  EXPECT_EQ(control.incident.on_alarm_cleared, firetrack::control::AlarmClearedAction::finish);
  EXPECT_EQ(control.incident.after_fires_out, firetrack::control::AfterFiresOut::idle);
}

TEST(ControlConfig, KeepingTheWaterOnIsRefusedWhereItCannotBeTrusted) {
  const std::string message = error_of(kValid + R"(
[control.faults.safe_state]
estop = "keep_water"
flow_lost = "keep_water"
camera_stal = "stop"
filter_not_in_position = "hold"
)");
  EXPECT_THAT(message, HasSubstr("site.toml:19: control.faults.safe_state.estop: \"keep_water\" "
                                 "is not allowed for this fault"));
  EXPECT_THAT(message,
              HasSubstr("site.toml:20: control.faults.safe_state.flow_lost: \"keep_water\""));
  EXPECT_THAT(message,
              HasSubstr("site.toml:21: control.faults.safe_state.camera_stal: unknown key"));
  EXPECT_THAT(
      message,
      HasSubstr("site.toml:22: control.faults.safe_state.filter_not_in_position: must be one of"));
}

TEST(ControlConfig, RulesAcrossKeysAreChecked) {
  const std::string message = error_of(kValid + R"(
[control.scan]
azimuth_min_deg = 90.0
azimuth_max_deg = 10.0
)");
  // A rule across keys names the key and its line, like any other problem.
  EXPECT_THAT(message, HasSubstr("site.toml:20: control.scan.azimuth_max_deg: must be greater "
                                 "than scan.azimuth_min_deg"));
}

TEST(ControlConfig, TheJetsBoundsAndTheReachAreReadAndChecked) {
  const auto config = parse_config(kValid + R"(
[control.jet_learning]
drag_max_per_m = 0.05
[control.reach]
beyond_reach = "nearest"
not_reached_warning_s = 20.0
)",
                                   "site.toml");
  EXPECT_EQ(config.control.jet_learning.drag_max_per_m, 0.05);
  EXPECT_EQ(config.control.reach.beyond_reach, firetrack::control::BeyondReach::nearest);
  EXPECT_EQ(config.control.reach.not_reached_warning_s, 20.0);
  const std::string message = error_of(kValid + R"(
[control.jet_learning]
drag_min_per_m = 0.05
drag_max_per_m = 0.01
max_shots = 3
[control.reach]
min_shots = 5
beyond_reach = "closest"
)");
  EXPECT_THAT(message, HasSubstr("site.toml:20: control.jet_learning.drag_max_per_m: must be at "
                                 "least jet_learning.drag_min_per_m"));
  EXPECT_THAT(message, HasSubstr("site.toml:23: control.reach.min_shots: must be at most "
                                 "jet_learning.max_shots"));
  EXPECT_THAT(message, HasSubstr("site.toml:24: control.reach.beyond_reach:"));
  // The gate by the model's prediction is gone, and says what replaced it.
  EXPECT_THAT(error_of(kValid + "\n[control.track]\nlanding_gate_m = 8.0\n"),
              HasSubstr("landing_azimuth_tolerance_deg"));
}

TEST(ControlConfig, TooFewConfirmFramesForTheTrackerWindowIsRefused) {
  const std::string message = error_of(kValid + R"(
[control.locate]
max_confirm_frames = 3
)");
  EXPECT_THAT(message, HasSubstr("locate.max_confirm_frames"));
}

namespace {

TEST(ConfigTestShots, AimsAreReadAndCheckedAgainstTheJointLimits) {
  const FiretrackConfig config = parse_config(kValid + R"(
[control.test_shots]
enabled = true
azimuths_deg = [30.0, 60.0]
elevations_deg = [40.0, 50.0, 60.0]
spray_s = 20.0
pause_s = 1.0
)",
                                              "site.toml");
  EXPECT_TRUE(config.control.test_shots.enabled);
  EXPECT_EQ(config.control.test_shots.azimuths_deg, (std::vector<double>{30.0, 60.0}));
  EXPECT_EQ(config.control.test_shots.elevations_deg.size(), 3u);
  EXPECT_DOUBLE_EQ(config.control.test_shots.spray_s, 20.0);
  EXPECT_DOUBLE_EQ(config.control.test_shots.pause_s, 1.0);

  // kValid's joint 2 goes to 120 degrees by default.
  const std::string beyond = error_of(kValid + R"(
[control.test_shots]
enabled = true
azimuths_deg = [30.0]
elevations_deg = [40.0, 125.0]
)");
  EXPECT_THAT(beyond, HasSubstr("control.test_shots.elevations_deg: 125 deg is "
                                "outside joint 2's limits 0 .. 120 deg"));
  const std::string empty = error_of(kValid + R"(
[control.test_shots]
enabled = true
elevations_deg = [40.0]
)");
  EXPECT_THAT(empty, HasSubstr("control.test_shots.azimuths_deg: enabled test shots need at "
                               "least one azimuth and one elevation"));
  EXPECT_THAT(error_of(kValid + "\n[control.test_shots]\nspray_s = 0.0\n"),
              HasSubstr("control.test_shots.spray_s"));
  // The key it replaced is named with what took its place, once.
  const std::string retired = error_of(kValid + "\n[control.test_shots]\nmax_spray_s = 12.0\n");
  EXPECT_THAT(retired, HasSubstr("control.test_shots.max_spray_s: replaced by spray_s"));
  EXPECT_THAT(retired, Not(HasSubstr("max_spray_s: unknown key")));
}

}  // namespace
