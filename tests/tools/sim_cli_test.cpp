// firetrack-sim run as a user runs it: --record writes the pictures and the
// report of the incident; a folder it cannot write is refused up front.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::run_process;
using testing::HasSubstr;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

// A short incident: the paper's nearest fire, 40 s of simulated time, long
// enough for either ring order to find it (outer_first meets it on the
// second ring, about 15 s after the alarm) and put it out.
std::filesystem::path write_short_scenario(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "short.toml";
  std::ofstream(path) << "duration_s = 40.0\nseed = 7\n[alarm]\nat_s = 1.0\n"
                         "[[fire]]\nx_m = 15.0\ny_m = 15.0\n";
  return path;
}

std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("firetrack_sim_cli_" + name + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(SimCli, RecordWritesTheTopDownPlotTheKeyFramesAndTheReport) {
  const std::filesystem::path dir = fresh_dir("record");
  const std::filesystem::path record = dir / "pictures";
  const ProcessResult result =
      run_process({built_executable("firetrack-sim"), "--scenario",
                   write_short_scenario(dir).string(), "--json", "--record", record.string()});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const nlohmann::json printed = nlohmann::json::parse(result.standard_output);
  ASSERT_EQ(printed.at("fires").size(), 1u);
  ASSERT_FALSE(printed.at("fires")[0].at("water_on_target_s").is_null()) << printed.dump(1);

  for (const char* name :
       {"topdown.png", "fire1_detected.png", "fire1_first_shot.png", "fire1_on_target.png"}) {
    const cv::Mat picture = cv::imread((record / name).string());
    ASSERT_FALSE(picture.empty()) << name << " missing or unreadable";
    EXPECT_GE(picture.cols, 640) << name;
    EXPECT_THAT(result.standard_error, HasSubstr((record / name).string()));
  }
  // The camera frames are enlarged from 640 x 360 for a person to see.
  EXPECT_EQ(cv::imread((record / "fire1_first_shot.png").string()).cols, 1280);

  std::ifstream report_file(record / "report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  EXPECT_EQ(report.at("outcome"), printed.at("outcome"));
  EXPECT_EQ(report.at("fires"), printed.at("fires"));
  std::filesystem::remove_all(dir);
}

TEST(SimCli, ARecordFolderThatCannotBeMadeIsABadArgument) {
  const std::filesystem::path dir = fresh_dir("bad_record");
  // A file stands where the folder should be.
  const std::filesystem::path blocker = dir / "taken";
  std::ofstream(blocker) << "not a folder";
  const ProcessResult result = run_process({built_executable("firetrack-sim"), "--scenario",
                                            write_short_scenario(dir).string(), "--record",
                                            (blocker / "pictures").string()});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr("--record"));
  EXPECT_THAT(result.standard_error, HasSubstr((blocker / "pictures").string()));
  std::filesystem::remove_all(dir);
}

}  // namespace
