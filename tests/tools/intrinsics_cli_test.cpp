// `firetrack-calibrate intrinsics` run as a user runs it: a folder of PNG
// chessboard photos in, one JSON object out, exit status 2 with the reason on
// bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "firetrack/app/config/config.hpp"
#include "paste_fragment.hpp"
#include "run_process.hpp"
#include "synthetic_chessboard.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::render_chessboard;
using firetrack::testing_support::run_process;
using firetrack::testing_support::standard_poses;
using firetrack::testing_support::SyntheticCamera;
using testing::HasSubstr;

const firetrack::app::calibration::ChessboardSpec kBoard{9, 6, 0.025};

ProcessResult calibrate(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), built_executable("firetrack-calibrate"));
  return run_process(arguments);
}

// A fresh folder with the first `good` standard poses and a plain wall.
std::filesystem::path photo_folder(const std::string& name, std::size_t good) {
  const auto folder = std::filesystem::temp_directory_path() /
                      ("firetrack_intrinsics_cli_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const auto poses = standard_poses();
  for (std::size_t i = 0; i < good && i < poses.size(); ++i) {
    cv::imwrite((folder / ("board" + std::to_string(i) + ".png")).string(),
                render_chessboard(SyntheticCamera{}, kBoard, poses[i]));
  }
  cv::Mat wall(480, 640, CV_8U, cv::Scalar(120));
  wall(cv::Rect(100, 100, 200, 150)).setTo(30);
  cv::imwrite((folder / "wall.png").string(), wall);
  return folder;
}

TEST(IntrinsicsCli, CalibratesAFolderAndWritesTheFragment) {
  const auto folder = photo_folder("good", 10);
  const auto fragment_path = folder / "camera.toml";
  const auto result = calibrate({"intrinsics", "--images", folder.string(), "--board", "9x6",
                                 "--square", "0.025", "--write-fragment", fragment_path.string()});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto output = nlohmann::json::parse(result.standard_output);
  const SyntheticCamera truth;
  EXPECT_NEAR(output.at("fx_px").get<double>(), truth.fx_px, 0.01 * truth.fx_px);
  EXPECT_NEAR(output.at("fy_px").get<double>(), truth.fy_px, 0.01 * truth.fy_px);
  EXPECT_NEAR(output.at("cx_px").get<double>(), truth.cx_px, 3.0);
  EXPECT_NEAR(output.at("cy_px").get<double>(), truth.cy_px, 3.0);
  EXPECT_EQ(output.at("distortion").size(), 5u);
  EXPECT_LT(output.at("rms_px").get<double>(), 0.3);
  EXPECT_EQ(output.at("images").at("used").size(), 10u);
  ASSERT_EQ(output.at("images").at("rejected").size(), 1u);
  const auto& wall = output.at("images").at("rejected")[0];
  EXPECT_EQ(wall.at("name"), "wall.png");
  EXPECT_EQ(wall.at("verdict"), "board_not_found");
  EXPECT_THAT(wall.at("reason").get<std::string>(), HasSubstr("board not found"));
  // Progress per photo on stderr.
  EXPECT_THAT(result.standard_error, HasSubstr("board3.png: board found"));
  EXPECT_THAT(result.standard_error, HasSubstr("wall.png: rejected, board not found"));
  // And before the fit itself, which reports nothing while it runs.
  EXPECT_THAT(result.standard_error, HasSubstr("intrinsics: fitting the camera to "));

  std::ifstream file(fragment_path);
  std::stringstream written;
  written << file.rdbuf();
  EXPECT_EQ(written.str(), output.at("config_fragment").get<std::string>());
  EXPECT_THAT(written.str(), HasSubstr("[camera]\n"));
  EXPECT_THAT(written.str(), HasSubstr("fx_px = "));

  // Pasted over the simulator's configuration, the loader reads it back.
  std::ifstream config_file(std::string(FIRETRACK_SOURCE_DIR) + "/config/sim.toml");
  std::stringstream config_text;
  config_text << config_file.rdbuf();
  const auto pasted = firetrack::app::parse_config(
      firetrack::testing_support::paste_fragment(config_text.str(), written.str()), "pasted.toml");
  EXPECT_EQ(pasted.camera.width_px, output.at("width_px").get<int>());
  EXPECT_EQ(pasted.camera.height_px, output.at("height_px").get<int>());
  EXPECT_NEAR(pasted.camera.fx_px, output.at("fx_px").get<double>(), 1e-3);
  EXPECT_NEAR(pasted.camera.cy_px, output.at("cy_px").get<double>(), 1e-3);
  EXPECT_NEAR(pasted.camera.distortion.k1, output.at("distortion")[0].get<double>(), 1e-6);
  std::filesystem::remove_all(folder);
}

TEST(IntrinsicsCli, RefusesTooFewPhotos) {
  const auto folder = photo_folder("few", 3);
  const auto result =
      calibrate({"intrinsics", "--images", folder.string(), "--board", "9x6", "--square", "0.025"});
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_THAT(result.standard_error, HasSubstr("only 3 of 4 photos are usable"));
  EXPECT_THAT(result.standard_error, HasSubstr("wall.png: board not found"));
  EXPECT_TRUE(result.standard_output.empty());
  std::filesystem::remove_all(folder);
}

TEST(IntrinsicsCli, RejectsBadArguments) {
  const auto folder = photo_folder("arguments", 0);
  const auto board = calibrate(
      {"intrinsics", "--images", folder.string(), "--board", "9by6", "--square", "0.025"});
  EXPECT_EQ(board.exit_status, 2);
  EXPECT_THAT(board.standard_error, HasSubstr("COLSxROWS"));
  const auto square =
      calibrate({"intrinsics", "--images", folder.string(), "--board", "9x6", "--square", "-1"});
  EXPECT_EQ(square.exit_status, 2);
  EXPECT_THAT(square.standard_error, HasSubstr("--square"));
  const auto missing = calibrate({"intrinsics", "--images", (folder / "nowhere").string(),
                                  "--board", "9x6", "--square", "0.025"});
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_THAT(missing.standard_error, HasSubstr("nowhere"));
  std::filesystem::remove_all(folder);
}

}  // namespace
