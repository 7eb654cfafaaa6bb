// `firetrack-calibrate aim-map`: the learned bins shown with their place on
// the ground, --reset removing the file, and a corrupt file named.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "firetrack/app/calibration/aim_map_store.hpp"
#include "firetrack/app/config/config.hpp"
#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::run_process;
using testing::HasSubstr;

const std::string kSimConfig = std::string(FIRETRACK_SOURCE_DIR) + "/config/sim.toml";

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("firetrack_aim_map_cli_" + name);
}

ProcessResult aim_map(const std::filesystem::path& file, bool reset = false) {
  std::vector<std::string> argv = {built_executable("firetrack-calibrate"),
                                   "aim-map",
                                   "--config",
                                   kSimConfig,
                                   "--file",
                                   file.string()};
  if (reset) argv.push_back("--reset");
  return run_process(argv);
}

TEST(AimMapCli, ShowsEachBinWhereItLiesThenResetForgetsIt) {
  const std::filesystem::path file = temp_path("map.json");
  const firetrack::app::FiretrackConfig config = firetrack::app::load_config(kSimConfig);
  firetrack::control::AimMap map(config.control.aim_map);
  // 10 deg by 5 m bins: azimuth index 22 is 40..50 deg, range index 7 is 35..40 m.
  map.restore({{22, 7, -0.25, 1.5, 3}});
  firetrack::app::AimMapStore(file, config.control.aim_map).save(map);

  const ProcessResult shown = aim_map(file);
  ASSERT_EQ(shown.exit_status, 0) << shown.standard_error;
  const nlohmann::json json = nlohmann::json::parse(shown.standard_output);
  EXPECT_TRUE(json.at("exists").get<bool>());
  ASSERT_EQ(json.at("bins").size(), 1u);
  const nlohmann::json& bin = json.at("bins")[0];
  EXPECT_DOUBLE_EQ(bin.at("azimuth_from_deg").get<double>(), 40.0);
  EXPECT_DOUBLE_EQ(bin.at("azimuth_to_deg").get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(bin.at("range_from_m").get<double>(), 35.0);
  EXPECT_DOUBLE_EQ(bin.at("range_to_m").get<double>(), 40.0);
  EXPECT_DOUBLE_EQ(bin.at("delta_theta2_deg").get<double>(), 1.5);
  EXPECT_EQ(bin.at("samples").get<int>(), 3);

  const ProcessResult reset = aim_map(file, true);
  ASSERT_EQ(reset.exit_status, 0) << reset.standard_error;
  EXPECT_THAT(reset.standard_error, HasSubstr("stop it first"));
  EXPECT_TRUE(nlohmann::json::parse(reset.standard_output).at("removed").get<bool>());
  EXPECT_FALSE(std::filesystem::exists(file));
  const ProcessResult empty = aim_map(file);
  ASSERT_EQ(empty.exit_status, 0) << empty.standard_error;
  EXPECT_TRUE(nlohmann::json::parse(empty.standard_output).at("bins").empty());

  // Again, with no file: nothing was removed, and it says so.
  const ProcessResult again = aim_map(file, true);
  ASSERT_EQ(again.exit_status, 0) << again.standard_error;
  EXPECT_FALSE(nlohmann::json::parse(again.standard_output).at("removed").get<bool>());
  EXPECT_THAT(again.standard_error, HasSubstr("there was no file"));
  EXPECT_THAT(again.standard_error, ::testing::Not(HasSubstr("removed")));
}

TEST(AimMapCli, ACorruptFileIsNamedAndStillResets) {
  const std::filesystem::path file = temp_path("corrupt.json");
  std::ofstream(file) << "{\"format\": \"firetrack-aim-map\", \"bins\": [";
  const ProcessResult shown = aim_map(file);
  EXPECT_EQ(shown.exit_status, 2);
  EXPECT_THAT(shown.standard_error, HasSubstr(file.string()));
  EXPECT_THAT(shown.standard_error, HasSubstr("is not used"));
  EXPECT_EQ(aim_map(file, true).exit_status, 0);
  EXPECT_FALSE(std::filesystem::exists(file));
}

}  // namespace
