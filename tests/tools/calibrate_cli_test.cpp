// firetrack-calibrate's geometry window, run as a user runs it: JSON on
// stdout, usage and exit status 2 on bad arguments, 3 where a pixel does not
// meet the ground.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::run_process;
using testing::HasSubstr;

const std::string kSimConfig = std::string(FIRETRACK_SOURCE_DIR) + "/config/sim.toml";
// The paper's camera (1280 x 720) mounted straight along the nozzle.
const std::string kPaperConfig = std::string(FIRETRACK_SOURCE_DIR) + "/config/firetrack.toml";

ProcessResult calibrate(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), built_executable("firetrack-calibrate"));
  return run_process(arguments);
}

nlohmann::json json_of(const ProcessResult& result) {
  EXPECT_EQ(result.exit_status, 0) << result.standard_error;
  return nlohmann::json::parse(result.standard_output);
}

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// Full precision: std::to_string's six decimals would move a pixel by 1e-5.
std::string text_of(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

TEST(CalibrateCli, ProjectThenLocateReturnsTheGroundPoint) {
  // Looking straight along the line of sight to (25, 25), the fire sits on
  // the image's centre column (cx = 639.5 for 1280 pixels).
  const std::string theta2 = text_of(degrees(std::atan(std::hypot(25.0, 25.0) / 25.0)));
  const auto projected = json_of(calibrate({"project", "--config", kPaperConfig, "--theta1", "45",
                                            "--theta2", theta2, "--ground", "25,25"}));
  ASSERT_TRUE(projected.at("visible").get<bool>());
  const double u = projected.at("pixel")[0].get<double>();
  const double v = projected.at("pixel")[1].get<double>();
  EXPECT_NEAR(u, 639.5, 1e-6);
  // The outlet (and camera) sits L = 0.6 m past the pivot along the same
  // line, so the fire stays on the optical axis: the image centre row too.
  EXPECT_NEAR(v, 359.5, 1e-6);

  const auto located =
      json_of(calibrate({"locate", "--config", kPaperConfig, "--theta1", "45", "--theta2", theta2,
                         "--pixel", text_of(u) + "," + text_of(v)}));
  EXPECT_NEAR(located.at("ground_m")[0].get<double>(), 25.0, 1e-3);
  EXPECT_NEAR(located.at("ground_m")[1].get<double>(), 25.0, 1e-3);
}

TEST(CalibrateCli, ProjectBehindTheCameraIsNotVisible) {
  const auto projected = json_of(calibrate({"project", "--config", kPaperConfig, "--theta1", "0",
                                            "--theta2", "60", "--ground", "-30,0"}));
  EXPECT_FALSE(projected.at("visible").get<bool>());
  EXPECT_TRUE(projected.at("pixel").is_null());
}

TEST(CalibrateCli, LocateAboveTheHorizonExitsWithStatusThree) {
  // With the nozzle level (theta2 = 90), the top row looks above the horizon.
  const ProcessResult result = calibrate(
      {"locate", "--config", kPaperConfig, "--theta1", "0", "--theta2", "90", "--pixel", "640,0"});
  EXPECT_EQ(result.exit_status, 3);
  const auto output = nlohmann::json::parse(result.standard_output);
  EXPECT_THAT(output.at("error").get<std::string>(), HasSubstr("horizon"));
}

TEST(CalibrateCli, AimGivesEquationEightAndTheCompensatedCommand) {
  const auto aim = json_of(calibrate({"aim", "--config", kSimConfig, "--target", "-45,-45"}));
  EXPECT_NEAR(aim.at("theta1_deg").get<double>(), -135.0, 1e-9);
  EXPECT_NEAR(aim.at("theta2_deg").get<double>(), degrees(std::atan(std::hypot(45.0, 45.0) / 25.0)),
              1e-9);
  EXPECT_GT(aim.at("compensation_deg").get<double>(), 0.0);
  EXPECT_NEAR(aim.at("command_theta2_deg").get<double>(),
              aim.at("theta2_deg").get<double>() + aim.at("compensation_deg").get<double>(), 1e-9);
  EXPECT_TRUE(aim.at("reachable").get<bool>());
}

TEST(CalibrateCli, AimBeyondTheMonitoringRadiusIsUnreachable) {
  const auto aim = json_of(calibrate({"aim", "--config", kSimConfig, "--target", "70,0"}));
  EXPECT_FALSE(aim.at("reachable").get<bool>());
  EXPECT_THAT(aim.at("reason").get<std::string>(), HasSubstr("monitoring radius"));
}

TEST(CalibrateCli, LayoutLocalisesThePapersFiresExactly) {
  const auto layout =
      json_of(calibrate({"layout", "--config", kSimConfig, "--scan-theta2", "72", "--fire", "15,15",
                         "--fire", "25,25", "--fire", "35,35", "--fire", "45,45"}));
  ASSERT_EQ(layout.at("fires").size(), 4u);
  for (const auto& fire : layout.at("fires")) {
    ASSERT_TRUE(fire.at("visible").get<bool>()) << fire.dump();
    EXPECT_LT(fire.at("localisation_error_m").get<double>(), 1e-6);
    EXPECT_TRUE(fire.at("aim").at("reachable").get<bool>());
  }
}

TEST(CalibrateCli, BadArgumentsGiveUsageAndStatusTwo) {
  const std::vector<std::vector<std::string>> bad_calls = {
      {},
      {"frobnicate"},
      {"project", "--config", kSimConfig, "--theta1", "0", "--theta2", "60"},
      {"project", "--config", kSimConfig, "--theta1", "0", "--theta2", "60", "--ground", "1"},
      {"project", "--config", kSimConfig, "--theta1", "zero", "--theta2", "60", "--ground", "1,2"},
      {"locate", "--config", kSimConfig, "--theta1", "0", "--theta2", "60", "--pixel", "1,2,3"},
      {"aim", "--target", "1,2"},
      {"aim", "--config", kSimConfig, "--target", "nan,2"},
  };
  for (const auto& call : bad_calls) {
    const ProcessResult result = calibrate(call);
    EXPECT_EQ(result.exit_status, 2) << testing::PrintToString(call);
    EXPECT_THAT(result.standard_error, HasSubstr("Usage")) << testing::PrintToString(call);
    EXPECT_TRUE(result.standard_output.empty()) << testing::PrintToString(call);
  }
}

TEST(CalibrateCli, BadConfigNamesFileLineAndKey) {
  const std::string path = testing::TempDir() + "/bad_firetrack.toml";
  {
    std::ifstream source(kSimConfig);
    std::string text((std::istreambuf_iterator<char>(source)), std::istreambuf_iterator<char>());
    text.replace(text.find("height_m = 25.0"), 15, "height_m = -25.0");
    std::ofstream(path) << text;
  }
  const ProcessResult result = calibrate({"aim", "--config", path, "--target", "1,2"});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr(path + ":"));
  EXPECT_THAT(result.standard_error, HasSubstr("robot.height_m: must be greater than 0"));
}

}  // namespace
