// firetrackd --check-config on what the daemon will need from the machine
// (files, folders, ports) and on the usual unit slips, each a
// configuration the schema accepts.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run_process.hpp"
#include "sim_daemon_config.hpp"

namespace firetrack::testing_support {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

// config/sim.toml with its relative paths made absolute and `edit` applied,
// in a folder of this test's own (tests run side by side).
class CheckConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fresh_folder("check-config-" + std::to_string(::getpid()) + "-" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(folder_);
    std::ifstream in(kSource / "config" / "sim.toml");
    std::stringstream text;
    text << in.rdbuf();
    config_ = text.str();
    replace("\"../scenarios/paper_45_45.toml\"",
            text_of('"', (kSource / "scenarios" / "paper_45_45.toml").string(), '"'));
    replace("\"../records/aim_map.json\"", text_of('"', (folder_ / "aim_map.json").string(), '"'));
    replace("\"../records/test-shots\"", text_of('"', (folder_ / "test-shots").string(), '"'));
    replace("directory = \"../records\"",
            text_of("directory = \"", (folder_ / "records").string(), '"'));
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  void replace(const std::string& from, const std::string& to) {
    const auto at = config_.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    config_.replace(at, from.size(), to);
  }

  ProcessResult check() {
    const std::filesystem::path path = folder_ / "firetrack.toml";
    std::ofstream(path) << config_;
    return run_process(
        {built_executable("firetrackd"), "--config", path.string(), "--check-config"});
  }

  std::filesystem::path folder_;
  std::string config_;
};

TEST_F(CheckConfig, TheShippedSimulatorConfigurationPassesWithoutWarnings) {
  const ProcessResult result = check();
  EXPECT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_output, HasSubstr("configuration OK\n"));
  EXPECT_THAT(result.standard_error, Not(HasSubstr("warning")));
}

// The ready configuration docs/commissioning-shots.md links, checked where
// it lies (its scenario and folders relative to config/).
TEST(CheckCommissioningConfig, PassesAsShippedWithoutWarnings) {
  const ProcessResult result =
      run_process({built_executable("firetrackd"), "--config",
                   (kSource / "config" / "commissioning-sim.toml").string(), "--check-config"});
  EXPECT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_output, HasSubstr("configuration OK\n"));
  EXPECT_THAT(result.standard_error, Not(HasSubstr("warning")));
}

TEST_F(CheckConfig, AScenarioThatDoesNotExistIsNamedByKeyAndResolvedPath) {
  replace(text_of('"', (kSource / "scenarios" / "paper_45_45.toml").string(), '"'),
          "\"../scenarios/missing.toml\"");
  const ProcessResult result = check();
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr("devices.sim.scenario"));
  // Resolved from the configuration's folder, as the daemon resolves it.
  EXPECT_THAT(
      result.standard_error,
      HasSubstr(text_of('"', (folder_.parent_path() / "scenarios" / "missing.toml").string(),
                        "\" does not exist")));
  EXPECT_THAT(result.standard_output, Not(HasSubstr("configuration OK")));
}

TEST_F(CheckConfig, TheDaemonRefusesAMissingScenarioNamingItsKeyToo) {
  replace(text_of('"', (kSource / "scenarios" / "paper_45_45.toml").string(), '"'),
          "\"../scenarios/missing.toml\"");
  const std::filesystem::path path = folder_ / "firetrack.toml";
  std::ofstream(path) << config_;
  // Bounded: a daemon that started anyway would run until stopped.
  const ProcessResult result = run_process(
      {"/usr/bin/timeout", "60", built_executable("firetrackd"), "--config", path.string()});
  EXPECT_EQ(result.exit_status, 2) << result.standard_error;
  EXPECT_THAT(result.standard_error,
              HasSubstr(text_of("devices.sim.scenario: \"",
                                (folder_.parent_path() / "scenarios" / "missing.toml").string(),
                                "\" cannot be used")));
}

TEST_F(CheckConfig, AScenarioThatDoesNotLoadShowsItsOwnProblems) {
  const std::filesystem::path scenario = folder_ / "bad-scenario.toml";
  std::ofstream(scenario) << "duration_s = -5\n";
  replace(text_of('"', (kSource / "scenarios" / "paper_45_45.toml").string(), '"'),
          text_of('"', scenario.string(), '"'));
  const ProcessResult result = check();
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr("devices.sim.scenario"));
  EXPECT_THAT(result.standard_error, HasSubstr("duration_s"));
}

TEST_F(CheckConfig, TheBmsAndTheLiveViewOnOnePortAreRefused) {
  replace("port = 8081", "port = 1502");
  const ProcessResult result = check();
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr("liveview.port: 1502 on 127.0.0.1 is [bms] port"));
}

TEST_F(CheckConfig, OnePortOnTwoDifferentAddressesIsFine) {
  replace("port = 8081", "port = 1502");
  replace("[liveview]\nenabled = true\naddress = \"127.0.0.1\"",
          "[liveview]\nenabled = true\naddress = \"127.0.0.2\"");
  const ProcessResult result = check();
  EXPECT_EQ(result.exit_status, 0) << result.standard_error;
}

TEST_F(CheckConfig, AFolderThatCannotBeMadeIsNamedByKey) {
  // A file where the records' folder would go above: nobody can make it.
  std::ofstream(folder_ / "plain-file") << "x";
  replace(text_of("directory = \"", (folder_ / "records").string(), '"'),
          text_of("directory = \"", (folder_ / "plain-file" / "records").string(), '"'));
  const ProcessResult result = check();
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr("records.directory"));
  EXPECT_THAT(result.standard_error, HasSubstr("plain-file\" above it is not a folder"));
}

TEST_F(CheckConfig, UnitSlipsAreWarnedAboutAndStillPass) {
  replace("monitoring_radius_m = 65.0", "monitoring_radius_m = 213.0");
  const auto mount = config_.find("mount_rotation_deg = [");
  ASSERT_NE(mount, std::string::npos);
  config_.replace(mount, config_.find('\n', mount) - mount,
                  "mount_rotation_deg = [0.0, -0.28, 0.0]");
  replace("height_m = 25.0", "height_m = 250.0");
  const ProcessResult result = check();
  EXPECT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_output, HasSubstr("configuration OK (3 warning(s) above)"));
  EXPECT_THAT(result.standard_error, HasSubstr("warning: camera.mount_rotation_deg"));
  EXPECT_THAT(result.standard_error, HasSubstr("would be [0, -16.04, 0]"));
  EXPECT_THAT(result.standard_error, HasSubstr("warning: robot.height_m: 250 m looks like"));
  EXPECT_THAT(result.standard_error, HasSubstr("warning: robot.monitoring_radius_m: 213 m"));
}

TEST_F(CheckConfig, BreakpointsInRadiansAndANegativeSlopeAreWarnedAbout) {
  replace("breakpoints_deg = [0.0, 35.0, 50.0, 55.0, 60.0, 65.0]",
          "breakpoints_deg = [0.0, 0.61, 0.87, 0.96, 1.05, 1.13]");
  replace("slopes = [0.0985, 0.2115, 0.4238, 0.2222, 1.2166]",
          "slopes = [0.0985, -0.2, 0.4238, 0.2222, 1.2166]");
  const ProcessResult result = check();
  EXPECT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_error, HasSubstr("warning: compensation.breakpoints_deg"));
  EXPECT_THAT(result.standard_error, HasSubstr("slope k2 = -0.2 is negative"));
}

}  // namespace
}  // namespace firetrack::testing_support
