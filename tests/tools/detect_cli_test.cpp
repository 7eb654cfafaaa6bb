// firetrack-detect as a user runs it: one JSON object per image, an error
// object and exit status 2 for a bad file while the others are still
// processed, annotated pictures on request, and the temporal confirmation
// over a video.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "../vision/jet_video_scene.hpp"
#include "firetrack/synthetic/synthetic_frames.hpp"
#include "run_process.hpp"

namespace {

namespace fs = std::filesystem;
using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::run_process;
using testing::HasSubstr;

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> objects;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) objects.push_back(nlohmann::json::parse(line));
  }
  return objects;
}

class DetectCli : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::path(testing::TempDir()) / ("detect_cli_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  firetrack::synthetic::IrScene flame_scene() const {
    firetrack::synthetic::IrScene scene;
    firetrack::synthetic::Flame flame;
    flame.base_centre_px = {640.0, 500.0};
    flame.width_px = 40.0;
    flame.height_px = 60.0;
    scene.flames = {flame};
    scene.imaging.noise_sigma = 2.0;
    return scene;
  }

  ProcessResult detect(std::vector<std::string> arguments) const {
    arguments.insert(arguments.begin(), built_executable("firetrack-detect"));
    return run_process(arguments);
  }

  fs::path folder_;
};

TEST_F(DetectCli, FlameImagesGiveOneObjectEachAndBadFilesAnErrorObject) {
  ASSERT_TRUE(
      cv::imwrite(path("fire.png"), firetrack::synthetic::render_ir_frame(flame_scene(), 0, 1)));
  ASSERT_TRUE(
      cv::imwrite(path("fire.jpg"), firetrack::synthetic::render_ir_frame(flame_scene(), 1, 1)));
  std::ofstream(path("corrupt.png")) << "\x89PNG\r\n\x1a\n this is not an image";
  const ProcessResult result = detect(
      {"flame", path("fire.png"), path("missing.png"), path("corrupt.png"), path("fire.jpg")});
  EXPECT_EQ(result.exit_status, 2);
  const auto objects = json_lines(result.standard_output);
  ASSERT_EQ(objects.size(), 4u) << result.standard_output;
  for (const std::size_t good : {std::size_t{0}, std::size_t{3}}) {
    const auto& flames = objects[good].at("flames");
    ASSERT_EQ(flames.size(), 1u) << objects[good].dump();
    EXPECT_NEAR(flames[0].at("bottom_px")[0].get<double>(), 640.0, 2.0);
    EXPECT_NEAR(flames[0].at("bottom_px")[1].get<double>(), 500.0, 2.0);
    EXPECT_EQ(flames[0].at("bbox_px").size(), 4u);
    EXPECT_FALSE(flames[0].at("confirmed").get<bool>());  // one picture never confirms
  }
  EXPECT_EQ(objects[1].at("image").get<std::string>(), path("missing.png"));
  EXPECT_THAT(objects[1].at("error").get<std::string>(), HasSubstr("does not exist"));
  EXPECT_THAT(objects[2].at("error").get<std::string>(), HasSubstr("corrupt"));
}

TEST_F(DetectCli, JetImageGivesTheLandingPointAndAnnotates) {
  firetrack::synthetic::VisibleScene scene;
  scene.jet.nozzle_px = {600.0, 719.0};
  scene.jet.landing_px = {680.0, 320.0};
  ASSERT_TRUE(
      cv::imwrite(path("shot.png"), firetrack::synthetic::render_visible_frame(scene, 0, 1)));
  const ProcessResult result =
      detect({"jet", "--nozzle", "600,719", "--annotate", path("annotated"), path("shot.png")});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto objects = json_lines(result.standard_output);
  ASSERT_EQ(objects.size(), 1u);
  const auto& jet = objects[0].at("jet");
  ASSERT_TRUE(jet.at("found").get<bool>());
  EXPECT_NEAR(jet.at("landing_px")[0].get<double>(), 680.0, 7.2);
  EXPECT_NEAR(jet.at("landing_px")[1].get<double>(), 320.0, 7.2);
  EXPECT_EQ(jet.at("line").size(), 2u);
  EXPECT_FALSE(jet.at("points").empty());
  const cv::Mat annotated = cv::imread(path("annotated/shot.png"));
  EXPECT_EQ(annotated.size(), cv::Size(1280, 720));
}

TEST_F(DetectCli, VideoConfirmsAFlickeringFlame) {
  cv::VideoWriter writer(path("fire.avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                         {1280, 720}, false);
  ASSERT_TRUE(writer.isOpened());
  for (int frame = 0; frame < 12; ++frame)
    writer.write(firetrack::synthetic::render_ir_frame(flame_scene(), frame, 1));
  writer.release();
  const ProcessResult result = detect({"flame", "--video", path("fire.avi")});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto objects = json_lines(result.standard_output);
  ASSERT_EQ(objects.size(), 12u);
  EXPECT_FALSE(objects[0].at("flames")[0].at("confirmed").get<bool>());
  const auto& last = objects.back().at("flames");
  ASSERT_EQ(last.size(), 1u);
  EXPECT_TRUE(last[0].at("confirmed").get<bool>());
  EXPECT_EQ(last[0].at("id"), objects[0].at("flames")[0].at("id"));
}

TEST_F(DetectCli, BadArgumentsGiveUsageAndStatusTwo) {
  for (const auto& call :
       std::vector<std::vector<std::string>>{{},
                                             {"flame"},
                                             {"jet", path("x.png")},
                                             {"jet", "--nozzle", "1", path("x.png")},
                                             {"flame", "--video", path("x.avi"), path("y.png")}}) {
    const ProcessResult result = detect(call);
    EXPECT_EQ(result.exit_status, 2) << testing::PrintToString(call);
    EXPECT_THAT(result.standard_error, HasSubstr("Usage")) << testing::PrintToString(call);
  }
  const ProcessResult missing_video = detect({"flame", "--video", path("none.avi")});
  EXPECT_EQ(missing_video.exit_status, 2);
  EXPECT_THAT(missing_video.standard_output, HasSubstr("does not exist"));
  std::ofstream(path("garbage.avi")) << "RIFF this is not a video";
  const ProcessResult garbage_video = detect({"flame", "--video", path("garbage.avi")});
  EXPECT_EQ(garbage_video.exit_status, 2);
  EXPECT_THAT(garbage_video.standard_output, HasSubstr("cannot be opened as a video"));
}

// A video of a jet: water off for 10 frames, landing for 20, then running
// off the top edge for 6 (drawn by tests/vision/jet_video_scene.hpp).
void write_jet_video(const std::string& file, std::vector<cv::Point2d>& landings) {
  const cv::Size size{640, 360};
  firetrack::test_scenes::JetVideoDrawer drawer(size, {300.0, 359.0}, 3);
  cv::VideoWriter writer(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, size, true);
  ASSERT_TRUE(writer.isOpened());
  for (int k = 0; k < 10; ++k) writer.write(drawer.draw({false, {}, 0.0}));
  for (int k = 0; k < 20; ++k) {
    landings.push_back({380.0 - k, 150.0 + 0.5 * k});
    writer.write(drawer.draw({true, landings.back(), -20.0}));
  }
  for (int k = 0; k < 6; ++k) writer.write(drawer.draw({true, {250.0, -60.0}, 20.0}));
}

TEST_F(DetectCli, JetVideoScoredAgainstItsTruth) {
  std::vector<cv::Point2d> landings;
  write_jet_video(path("jet.avi"), landings);
  {
    std::ofstream truth(path("truth.csv"));
    truth << "frame,u,v\n# frame 2 is in the reference: not scored\n2,1,1\n";
    for (std::size_t k = 0; k < landings.size(); ++k)
      truth << 10 + k << "," << landings[k].x << "," << landings[k].y << "\n";
    for (int k = 30; k < 36; ++k) truth << k << ",out,out\n";
  }
  const ProcessResult result = detect({"jet", "--video", path("jet.avi"), "--nozzle", "300,359",
                                       "--reference-frames", "10", "--truth", path("truth.csv")});
  ASSERT_EQ(result.exit_status, 0) << result.standard_output << result.standard_error;
  const auto objects = json_lines(result.standard_output);
  ASSERT_EQ(objects.size(), 37u);  // 36 frames and the score
  EXPECT_TRUE(objects[9].at("reference").get<bool>());
  EXPECT_EQ(objects[10].at("jet").at("landing"), "in_view");
  EXPECT_EQ(objects[35].at("jet").at("landing"), "out_of_view");
  EXPECT_TRUE(objects[35].at("jet").at("jet_found").get<bool>());
  EXPECT_LE(objects[35].at("jet").at("exit_px")[1].get<double>(), 3.0);
  const auto& score = objects.back().at("score");
  for (const char* kind : {"frame", "window"}) {
    const auto& in_view = score.at(kind).at("in_view");
    EXPECT_EQ(in_view.at("frames"), 20) << kind;
    EXPECT_GE(in_view.at("found_rate").get<double>(), 0.95) << kind;
    EXPECT_EQ(score.at(kind).at("out_of_view").at("frames"), 6) << kind;
    EXPECT_EQ(score.at(kind).at("out_of_view").at("landings_reported"), 0) << kind;
    EXPECT_EQ(score.at(kind).at("reference_frames_skipped"), 1) << kind;
  }
  // 1% and 2% of the height.
  EXPECT_LE(score.at("frame").at("in_view").at("median_error_px").get<double>(), 3.6);
  EXPECT_LE(score.at("frame").at("in_view").at("p90_error_px").get<double>(), 7.2);
  EXPECT_EQ(score.at("frame").at("out_of_view").at("reported_out_of_view"), 6);
  std::cout << "score: " << score.dump() << "\n";
}

TEST_F(DetectCli, JetVideoBadInputNamesTheFileAndLine) {
  std::vector<cv::Point2d> landings;
  write_jet_video(path("jet.avi"), landings);
  const auto jet_video = [&](const std::string& video, const std::string& nozzle,
                             const std::string& truth) {
    std::vector<std::string> call = {"jet", "--video", video, "--nozzle", nozzle};
    if (!truth.empty()) call.insert(call.end(), {"--truth", truth});
    return detect(call);
  };
  const ProcessResult missing = jet_video(path("none.avi"), "300,359", "");
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_THAT(missing.standard_output, HasSubstr("none.avi"));
  EXPECT_THAT(missing.standard_output, HasSubstr("does not exist"));

  std::ofstream(path("bad.csv")) << "frame,u,v\n10,380,150\n11,380\n";
  const ProcessResult bad_line = jet_video(path("jet.avi"), "300,359", path("bad.csv"));
  EXPECT_EQ(bad_line.exit_status, 2);
  EXPECT_THAT(bad_line.standard_output, HasSubstr("bad.csv:3: expected frame,u,v"));
  std::ofstream(path("bad_number.csv")) << "10,380,1e\n";
  const ProcessResult bad_number = jet_video(path("jet.avi"), "300,359", path("bad_number.csv"));
  EXPECT_EQ(bad_number.exit_status, 2);
  EXPECT_THAT(bad_number.standard_output, HasSubstr("bad_number.csv:1: u and v must be numbers"));
  std::ofstream(path("twice.csv")) << "10,380,150\n10,out,out\n";
  const ProcessResult twice = jet_video(path("jet.avi"), "300,359", path("twice.csv"));
  EXPECT_EQ(twice.exit_status, 2);
  EXPECT_THAT(twice.standard_output, HasSubstr("twice.csv:2: frame 10 is given twice"));
  const ProcessResult no_truth = jet_video(path("jet.avi"), "300,359", path("none.csv"));
  EXPECT_EQ(no_truth.exit_status, 2);
  EXPECT_THAT(no_truth.standard_output, HasSubstr("none.csv: cannot be opened"));

  const ProcessResult outside = jet_video(path("jet.avi"), "700,359", "");
  EXPECT_EQ(outside.exit_status, 2);
  EXPECT_THAT(outside.standard_output, HasSubstr("the nozzle (700, 359) lies outside the frame"));
  ASSERT_TRUE(cv::imwrite(path("still.png"), cv::Mat(100, 100, CV_8UC3, cv::Scalar(90, 90, 90))));
  const ProcessResult outside_image = detect({"jet", "--nozzle", "300,50", path("still.png")});
  EXPECT_EQ(outside_image.exit_status, 2);
  EXPECT_THAT(outside_image.standard_output, HasSubstr("lies outside the frame (100x100 px)"));

  for (const auto& call : std::vector<std::vector<std::string>>{
           {"jet", "--nozzle", "1,1"},
           {"jet", "--nozzle", "1,1", "--video", path("jet.avi"), path("still.png")},
           {"jet", "--nozzle", "1,1", "--truth", path("bad.csv"), path("still.png")},
           {"jet", "--nozzle", "1,1", "--video", path("jet.avi"), "--reference-frames", "0"}}) {
    const ProcessResult result = detect(call);
    EXPECT_EQ(result.exit_status, 2) << testing::PrintToString(call);
    EXPECT_THAT(result.standard_error, HasSubstr("Usage")) << testing::PrintToString(call);
  }
}

}  // namespace
