// firetrack-campaign run as a user runs it, on a few short trials: a bad
// distributions file is refused with file, line and key (exit 2), a worker
// that crashes or hangs is a trial with that cause and the campaign goes
// on, --out writes each trial's files and they re-run with firetrack-sim to
// the same report, and a trial re-run alone is the trial of the campaign.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::run_process;
using testing::HasSubstr;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("firetrack_campaign_cli_" + name + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Short trials: fires no farther than 30 m, so that some are put out
// within the 25 s each trial runs.
std::filesystem::path short_trials(const std::filesystem::path& dir, double duration_s = 25.0) {
  const std::filesystem::path path = dir / "short.toml";
  std::ofstream(path) << "[trial]\nduration_s = " << duration_s
                      << "\n[fire]\nreach_share = 0.45\ndiameter_m = [1.0, 2.0]\n";
  return path;
}

std::vector<std::string> campaign(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), built_executable("firetrack-campaign"));
  return arguments;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

// A report without the figures that depend on the machine's speed.
nlohmann::json without_timings(nlohmann::json report) {
  for (const char* key : {"wall_s", "cycle_ms_p50", "cycle_ms_p99"}) report.erase(key);
  return report;
}

TEST(CampaignCli, ADistributionsFileWithMistakesIsRefusedWithFileLineAndKey) {
  const std::filesystem::path dir = fresh_dir("bad");
  const std::filesystem::path bad = dir / "bad.toml";
  std::ofstream(bad) << "[jet]\ndrag_factr = [1.0, 2.0]\n\n[fire]\ndiameter_m = [3.0, 0.3]\n";
  const ProcessResult result =
      run_process(campaign({"--trials", "2", "--distributions", bad.string()}));
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr(bad.string() + ":2: jet.drag_factr: unknown key"));
  EXPECT_THAT(result.standard_error,
              HasSubstr(bad.string() + ":5: fire.diameter_m: the low end 3 is above"));
  EXPECT_TRUE(result.standard_output.empty());

  const ProcessResult missing =
      run_process(campaign({"--trials", "2", "--distributions", (dir / "none.toml").string()}));
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_THAT(missing.standard_error, HasSubstr("none.toml"));
  std::filesystem::remove_all(dir);
}

TEST(CampaignCli, FactorsBeyondWhatTheWorldTakesAreABadFile) {
  const std::filesystem::path dir = fresh_dir("factor");
  const std::filesystem::path strong = dir / "strong.toml";
  std::ofstream(strong) << "[jet]\npressure_factor = [1.0, 7.0]\n";
  const ProcessResult result =
      run_process(campaign({"--trials", "1", "--distributions", strong.string()}));
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr(strong.string() + ": jet.pressure_factor:"));
  std::filesystem::remove_all(dir);
}

TEST(CampaignCli, BadArgumentsAreRefused) {
  EXPECT_EQ(run_process(campaign({"--seed", "3"})).exit_status, 2);  // no --trials
  const ProcessResult beyond = run_process(campaign({"--trials", "3", "--trial", "3"}));
  EXPECT_EQ(beyond.exit_status, 2);
  EXPECT_THAT(beyond.standard_error, HasSubstr("0 to 2"));
}

TEST(CampaignCli, ACrashedWorkerIsAFailedTrialAndTheCampaignGoesOn) {
  const std::filesystem::path dir = fresh_dir("crash");
  const ProcessResult result = run_process(
      campaign({"--trials", "2", "--seed", "5", "--jobs", "2", "--json", "--distributions",
                short_trials(dir, 10.0).string(), "--test-crash-trial", "1"}));
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const nlohmann::json printed = nlohmann::json::parse(result.standard_output);
  const nlohmann::json& trials = printed.at("trials");
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_NE(trials[0].at("cause"), "crashed");
  EXPECT_FALSE(trials[0].at("result").at("outcome").is_null());
  EXPECT_EQ(trials[1].at("cause"), "crashed");
  EXPECT_THAT(trials[1].at("detail").get<std::string>(), HasSubstr("signal 6"));
  // What it drew before it died is kept, with its seed.
  EXPECT_EQ(trials[1].at("draw").at("seed"), trials[1].at("seed"));
  EXPECT_EQ(printed.at("summary").at("failures").at("crashed"), 1);
  // Not a terminal: a line per trial.
  EXPECT_THAT(result.standard_error, HasSubstr("trial 2/2 (index"));
  EXPECT_THAT(result.standard_error, HasSubstr("crashed: killed by signal 6"));
  std::filesystem::remove_all(dir);
}

TEST(CampaignCli, AHungWorkerIsKilledAtTheWallBoundAndReportedHung) {
  const std::filesystem::path dir = fresh_dir("hang");
  const ProcessResult result = run_process(
      campaign({"--trials", "4", "--trial", "3", "--json", "--trial-timeout", "2",
                "--distributions", short_trials(dir, 10.0).string(), "--test-hang-trial", "3"}));
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const nlohmann::json printed = nlohmann::json::parse(result.standard_output);
  ASSERT_EQ(printed.at("trials").size(), 1u);
  const nlohmann::json& hung = printed.at("trials")[0];
  EXPECT_EQ(hung.at("index"), 3);
  EXPECT_EQ(hung.at("cause"), "hung");
  EXPECT_THAT(hung.at("detail").get<std::string>(), HasSubstr("killed"));
  EXPECT_GE(hung.at("result").at("wall_s").get<double>(), 2.0);
  EXPECT_EQ(printed.at("summary").at("failures").at("hung"), 1);
  std::filesystem::remove_all(dir);
}

TEST(CampaignCli, OutWritesEachTrialsFilesThatReRunToTheSameReport) {
  const std::filesystem::path dir = fresh_dir("out");
  const std::filesystem::path out = dir / "campaign";
  const std::filesystem::path distributions = short_trials(dir);
  const std::string config = (kSource / "config" / "sim.toml").string();
  const ProcessResult result = run_process(
      campaign({"--trials", "2", "--seed", "9", "--jobs", "2", "--json", "--config", config,
                "--distributions", distributions.string(), "--out", out.string()}));
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const nlohmann::json printed = nlohmann::json::parse(result.standard_output);
  for (const char* key :
       {"extinguished_fraction", "water_on_target_s_median", "water_on_target_s_p90",
        "final_landing_error_m_median", "final_landing_error_m_p90", "extinguish_s_mean",
        "off_target_water_s_median"}) {
    EXPECT_TRUE(printed.at("summary").contains(key)) << key;
  }
  EXPECT_EQ(read_json(out / "campaign.json"), printed);
  for (const char* picture : {"final_landing_error.png", "water_on_target.png"}) {
    EXPECT_FALSE(cv::imread((out / picture).string()).empty()) << picture;
  }
  EXPECT_TRUE(std::filesystem::exists(out / "summary.txt"));

  const nlohmann::json& trials = printed.at("trials");
  ASSERT_EQ(trials.size(), 2u);
  for (const nlohmann::json& trial : trials) {
    const std::filesystem::path trial_dir = trial.at("dir").get<std::string>();
    EXPECT_EQ(trial_dir.parent_path(), out);
    const nlohmann::json report = read_json(trial_dir / "report.json");
    EXPECT_EQ(read_json(trial_dir / "draw.json"), trial.at("draw"));
    EXPECT_EQ(report.at("fires")[0].at("final_landing_error_m"),
              trial.at("result").at("final_landing_error_m"));
    // The trial alone, from its file, with firetrack-sim: the same incident.
    const ProcessResult again =
        run_process({built_executable("firetrack-sim"), "--scenario",
                     (trial_dir / "scenario.toml").string(), "--config", config, "--json"});
    ASSERT_EQ(again.exit_status, 0) << again.standard_error;
    EXPECT_EQ(without_timings(nlohmann::json::parse(again.standard_output)),
              without_timings(report))
        << trial_dir;
  }

  // And one trial of the campaign re-run alone draws and ends the same.
  const ProcessResult alone =
      run_process(campaign({"--trials", "2", "--trial", "1", "--seed", "9", "--json", "--config",
                            config, "--distributions", distributions.string()}));
  ASSERT_EQ(alone.exit_status, 0) << alone.standard_error;
  const nlohmann::json rerun = nlohmann::json::parse(alone.standard_output).at("trials").at(0);
  EXPECT_EQ(rerun.at("seed"), trials[1].at("seed"));
  EXPECT_EQ(rerun.at("draw"), trials[1].at("draw"));
  EXPECT_EQ(rerun.at("cause"), trials[1].at("cause"));
  nlohmann::json rerun_result = rerun.at("result");
  nlohmann::json first_result = trials[1].at("result");
  rerun_result.erase("wall_s");
  first_result.erase("wall_s");
  EXPECT_EQ(rerun_result, first_result);
  std::filesystem::remove_all(dir);
}

TEST(CampaignCli, TheTableNamesEveryFailureCauseAndWhatIsNotYetApplied) {
  const std::filesystem::path dir = fresh_dir("table");
  const ProcessResult result = run_process(campaign(
      {"--trials", "1", "--distributions", short_trials(dir, 10.0).string(), "--jobs", "1"}));
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  for (const char* text : {"trials", "extinguished", "failures by cause", "not extinguished",
                           "crashed", "hung", "alarm to water on target", "time to extinguish",
                           "first landing error", "final landing error", "water off target",
                           "not yet applied", "jet.valve_stroke_s -> supply.valve_stroke_s"}) {
    EXPECT_THAT(result.standard_output, HasSubstr(text));
  }
  std::filesystem::remove_all(dir);
}

TEST(CampaignCli, DistributionKeysPrintsTheDescriptorsMarkdown) {
  const ProcessResult result = run_process(campaign({"--distribution-keys"}));
  ASSERT_EQ(result.exit_status, 0);
  EXPECT_THAT(result.standard_output, testing::StartsWith("### `[trial]`\n"));
  EXPECT_THAT(result.standard_output, HasSubstr("| `drag_factor` | 2 numbers |"));
}

}  // namespace
