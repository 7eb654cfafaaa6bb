// `firetrack-calibrate install` run as an integrator runs it: sightings
// simulated from a known installation in, the estimates and the config
// fragment out; a bad file refused naming the file and line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "firetrack/app/config/config.hpp"
#include "firetrack/geometry/localisation.hpp"
#include "paste_fragment.hpp"
#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::run_process;
using testing::HasSubstr;

const std::string kSimConfig = std::string(FIRETRACK_SOURCE_DIR) + "/config/sim.toml";

ProcessResult calibrate(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), built_executable("firetrack-calibrate"));
  return run_process(arguments);
}

std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("firetrack_install_cli_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string text_of(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// sim.toml's installation, 0.2 m higher and with both joints off zero
// (the mount pitch, which the command holds, stays as believed).
firetrack::geometry::RobotGeometry true_robot(const firetrack::app::FiretrackConfig& config) {
  auto robot = config.robot;
  robot.height_m += 0.2;
  robot.joint1_zero_offset_deg += 0.5;
  robot.joint2_zero_offset_deg -= 0.8;
  robot.camera_mount.roll_deg += 0.3;
  robot.camera_mount.yaw_deg -= 0.2;
  return robot;
}

std::string observations_file(const firetrack::app::FiretrackConfig& config) {
  using firetrack::geometry::CameraModel;
  using firetrack::geometry::GroundLocaliser;
  using firetrack::geometry::RobotKinematics;
  const auto truth = true_robot(config);
  const GroundLocaliser localiser{RobotKinematics(truth), CameraModel(config.camera)};
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::ostringstream out;
  const std::vector<std::pair<double, double>> markers{{8.0, 3.0},     {20.0, -6.0}, {-5.0, 15.0},
                                                       {-30.0, -10.0}, {12.0, 35.0}, {3.0, -45.0}};
  int index = 0;
  for (const auto& [x, y] : markers) {
    ++index;
    const double azimuth_deg = std::atan2(y, x) * 180.0 / std::numbers::pi;
    const double down_deg = std::atan2(std::hypot(x, y), truth.height_m) * 180.0 / std::numbers::pi;
    for (double d1 : {-10.0, 0.0, 10.0}) {
      for (double d2 : {-6.0, 0.0, 6.0}) {
        const firetrack::geometry::JointAngles joints{azimuth_deg + d1, down_deg + 16.0 + d2};
        const auto pixel = localiser.pixel_from_ground({x, y}, joints);
        if (!pixel) continue;
        out << "[[observation]]\nmarker = \"M" << index << "\"\nx_m = " << text_of(x)
            << "\ny_m = " << text_of(y) << "\nu_px = " << text_of(pixel->x() + noise(random))
            << "\nv_px = " << text_of(pixel->y() + noise(random))
            << "\ntheta1_deg = " << text_of(joints.theta1_deg)
            << "\ntheta2_deg = " << text_of(joints.theta2_deg) << "\n\n";
      }
    }
  }
  return out.str();
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(InstallCli, EstimatesTheInstallationAndWritesTheFragment) {
  const auto config = firetrack::app::load_config(kSimConfig);
  const std::string observations = temporary_path("observations.toml");
  const std::string fragment = temporary_path("fragment.toml");
  write_file(observations, observations_file(config));
  const ProcessResult result = calibrate({"install", "--config", kSimConfig, "--observations",
                                          observations, "--write-fragment", fragment});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto json = nlohmann::json::parse(result.standard_output);
  EXPECT_TRUE(json.at("accepted").get<bool>());
  const auto truth = true_robot(config);
  // Within four standard deviations (reported for 0.5 px noise, scaled to
  // the 0.3 px simulated here).
  const auto& estimate = json.at("estimate");
  const auto& sd = json.at("standard_deviation");
  const double scale = 4.0 * 0.3 / 0.5;
  EXPECT_NEAR(estimate.at("height_m").get<double>(), truth.height_m,
              scale * sd.at("height_m").get<double>());
  for (const std::string name : {"joint1_zero_offset_deg", "joint2_zero_offset_deg"}) {
    const double truth_deg = name == "joint1_zero_offset_deg" ? truth.joint1_zero_offset_deg
                                                              : truth.joint2_zero_offset_deg;
    EXPECT_NEAR(estimate.at(name).get<double>(), truth_deg, scale * sd.at(name).get<double>())
        << name;
  }
  EXPECT_NEAR(estimate.at("mount_rotation_deg")[0].get<double>(), truth.camera_mount.roll_deg,
              scale * sd.at("mount_roll_deg").get<double>());
  EXPECT_NEAR(estimate.at("mount_rotation_deg")[2].get<double>(), truth.camera_mount.yaw_deg,
              scale * sd.at("mount_yaw_deg").get<double>());
  EXPECT_EQ(json.at("held"), nlohmann::json::array({"mount_pitch_deg"}));
  EXPECT_EQ(json.at("markers").size(), 6u);
  EXPECT_LT(json.at("rms_px").get<double>(), 0.6);
  EXPECT_THAT(json.at("config_fragment").get<std::string>(), HasSubstr("mount_rotation_deg = ["));
  std::ifstream written(fragment);
  std::stringstream text;
  text << written.rdbuf();
  EXPECT_EQ(text.str(), json.at("config_fragment").get<std::string>());

  // Pasted over the configuration, the loader reads the estimate back.
  std::ifstream config_file(kSimConfig);
  std::stringstream config_text;
  config_text << config_file.rdbuf();
  const auto pasted = firetrack::app::parse_config(
      firetrack::testing_support::paste_fragment(config_text.str(), text.str()), "pasted.toml");
  EXPECT_NEAR(pasted.robot.height_m, estimate.at("height_m").get<double>(), 1e-4);
  EXPECT_NEAR(pasted.robot.joint1_zero_offset_deg,
              estimate.at("joint1_zero_offset_deg").get<double>(), 1e-4);
  EXPECT_NEAR(pasted.robot.joint2_zero_offset_deg,
              estimate.at("joint2_zero_offset_deg").get<double>(), 1e-4);
  EXPECT_NEAR(pasted.robot.camera_mount.roll_deg,
              estimate.at("mount_rotation_deg")[0].get<double>(), 1e-4);
  EXPECT_NEAR(pasted.robot.camera_mount.yaw_deg, estimate.at("mount_rotation_deg")[2].get<double>(),
              1e-4);
  // What the fragment does not name stays as it was.
  EXPECT_EQ(pasted.robot.link_m, config.robot.link_m);
  std::filesystem::remove(observations);
  std::filesystem::remove(fragment);
}

TEST(InstallCli, ABadFileIsRefusedNamingFileAndLine) {
  const std::string observations = temporary_path("bad.toml");
  write_file(observations,
             "[[observation]]\nmarker = \"M1\"\nx_m = 1.0\ny_m = 2.0\nu_px = 10.0\n"
             "v_px = \"twenty\"\ntheta1_deg = 0.0\ntheta2_deg = 50.0\n");
  const ProcessResult result =
      calibrate({"install", "--config", kSimConfig, "--observations", observations});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr(observations + ":6"));
  EXPECT_THAT(result.standard_error, HasSubstr("v_px"));
  std::filesystem::remove(observations);
}

TEST(InstallCli, TooFewMarkersAreRefusedWithTheReason) {
  const std::string observations = temporary_path("two.toml");
  write_file(observations,
             "[[observation]]\nmarker = \"M1\"\nx_m = 8.0\ny_m = 3.0\nu_px = 320.0\n"
             "v_px = 180.0\ntheta1_deg = 20.0\ntheta2_deg = 35.0\n\n"
             "[[observation]]\nmarker = \"M2\"\nx_m = 20.0\ny_m = -6.0\nu_px = 320.0\n"
             "v_px = 180.0\ntheta1_deg = -16.0\ntheta2_deg = 56.0\n");
  const ProcessResult result =
      calibrate({"install", "--config", kSimConfig, "--observations", observations});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr("2 distinct marker"));
  const auto json = nlohmann::json::parse(result.standard_output);
  EXPECT_EQ(json.at("verdict"), "too_few_observations");
  std::filesystem::remove(observations);
}

TEST(InstallCli, ANoiseOrRmsLimitThatIsNotPositiveIsRefused) {
  const std::string observations = temporary_path("noise.toml");
  write_file(observations,
             "[[observation]]\nmarker = \"M1\"\nx_m = 8.0\ny_m = 3.0\nu_px = 320.0\n"
             "v_px = 180.0\ntheta1_deg = 20.0\ntheta2_deg = 35.0\n");
  for (const auto& option : {std::pair{"--pixel-noise-px", "0"},
                             std::pair{"--pixel-noise-px", "-3"}, std::pair{"--max-rms-px", "0"}}) {
    const ProcessResult result = calibrate({"install", "--config", kSimConfig, "--observations",
                                            observations, option.first, option.second});
    EXPECT_EQ(result.exit_status, 2) << option.first << ' ' << option.second;
    EXPECT_THAT(result.standard_error, HasSubstr(option.first)) << option.second;
    EXPECT_TRUE(result.standard_output.empty());
  }
  std::filesystem::remove(observations);
}

}  // namespace
