// The intrinsics calibration against synthetic photos of known truth: a
// pinhole camera with a little distortion, a 9x6 board at eight poses.

#include "firetrack/app/calibration/intrinsics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "synthetic_chessboard.hpp"

namespace {

using firetrack::app::calibration::calibrate_intrinsics;
using firetrack::app::calibration::camera_config_fragment;
using firetrack::app::calibration::ChessboardSpec;
using firetrack::app::calibration::ImageReport;
using firetrack::app::calibration::ImageVerdict;
using firetrack::app::calibration::IntrinsicsError;
using firetrack::app::calibration::IntrinsicsOptions;
using firetrack::app::calibration::IntrinsicsResult;
using firetrack::app::calibration::NamedImage;
using firetrack::app::calibration::parse_board_size;
using firetrack::app::calibration::read_image_directory;
using firetrack::testing_support::BoardPose;
using firetrack::testing_support::render_chessboard;
using firetrack::testing_support::standard_poses;
using firetrack::testing_support::SyntheticCamera;
using testing::HasSubstr;

const ChessboardSpec kBoard{9, 6, 0.025};

IntrinsicsOptions options() {
  IntrinsicsOptions result;
  result.board = kBoard;
  return result;
}

// Rendering is the slow part (undistorting every pixel): once per suite.
const std::vector<NamedImage>& good_photos() {
  static const std::vector<NamedImage> photos = [] {
    std::vector<NamedImage> result;
    int index = 0;
    for (const BoardPose& pose : standard_poses()) {
      result.push_back({"pose" + std::to_string(index++) + ".png",
                        render_chessboard(SyntheticCamera{}, kBoard, pose)});
    }
    return result;
  }();
  return photos;
}

const ImageReport& report_named(const IntrinsicsResult& result, const std::string& name) {
  for (const auto& report : result.images) {
    if (report.name == name) return report;
  }
  throw std::runtime_error("no report for " + name);
}

// A scene with edges but no chessboard: sharp, so "board not found".
cv::Mat scene_without_board() {
  cv::Mat image(480, 640, CV_8U, cv::Scalar(110));
  cv::RNG random(7);
  for (int i = 0; i < 60; ++i) {
    const cv::Point centre(random.uniform(0, 640), random.uniform(0, 480));
    cv::circle(image, centre, random.uniform(5, 60), cv::Scalar(random.uniform(0, 255)),
               cv::FILLED);
  }
  return image;
}

TEST(Intrinsics, RecoversTheKnownCamera) {
  const SyntheticCamera truth;
  const IntrinsicsResult result = calibrate_intrinsics(good_photos(), options());
  EXPECT_EQ(result.width_px, 640);
  EXPECT_EQ(result.height_px, 480);
  EXPECT_NEAR(result.fx_px, truth.fx_px, 0.01 * truth.fx_px);
  EXPECT_NEAR(result.fy_px, truth.fy_px, 0.01 * truth.fy_px);
  EXPECT_NEAR(result.cx_px, truth.cx_px, 3.0);
  EXPECT_NEAR(result.cy_px, truth.cy_px, 3.0);
  EXPECT_NEAR(result.distortion[0], truth.distortion[0], 0.03);
  EXPECT_LT(result.rms_px, 0.3);
  ASSERT_EQ(result.images.size(), good_photos().size());
  for (const auto& report : result.images) {
    EXPECT_EQ(report.verdict, ImageVerdict::used) << report.name << ": " << report.reason;
    ASSERT_TRUE(report.reprojection_rms_px.has_value()) << report.name;
    EXPECT_LT(*report.reprojection_rms_px, 0.3) << report.name;
    EXPECT_FALSE(report.outlier) << report.name;
  }
}

TEST(Intrinsics, RejectsTheBadPhotosWithTheirReasons) {
  std::vector<NamedImage> photos = good_photos();
  cv::Mat blurred;
  cv::GaussianBlur(photos[1].image, blurred, cv::Size(0, 0), 6.0);
  photos.push_back({"blurred.png", blurred});
  photos.push_back({"wall.png", scene_without_board()});
  cv::Mat small;
  cv::resize(photos[2].image, small, cv::Size(320, 240));
  photos.push_back({"small.png", small});
  photos.push_back({"broken.png", cv::Mat()});

  std::vector<std::string> progress_names;
  const IntrinsicsResult result = calibrate_intrinsics(
      photos, options(), [&](const ImageReport& report) { progress_names.push_back(report.name); });
  EXPECT_EQ(progress_names.size(), photos.size());

  const auto& blur = report_named(result, "blurred.png");
  EXPECT_EQ(blur.verdict, ImageVerdict::blurred) << blur.reason;
  EXPECT_THAT(blur.reason, HasSubstr("blurred: Laplacian variance"));
  ASSERT_TRUE(blur.sharpness.has_value());
  EXPECT_LT(*blur.sharpness, options().min_sharpness);

  const auto& wall = report_named(result, "wall.png");
  EXPECT_EQ(wall.verdict, ImageVerdict::board_not_found) << wall.reason;
  EXPECT_THAT(wall.reason, HasSubstr("board not found (9x6 inner corners)"));

  const auto& odd = report_named(result, "small.png");
  EXPECT_EQ(odd.verdict, ImageVerdict::wrong_size);
  EXPECT_THAT(odd.reason, HasSubstr("320x240, the other photos are 640x480"));

  EXPECT_EQ(report_named(result, "broken.png").verdict, ImageVerdict::unreadable);
  // The good ones still calibrate the camera.
  EXPECT_NEAR(result.fx_px, SyntheticCamera{}.fx_px, 0.01 * SyntheticCamera{}.fx_px);
}

TEST(Intrinsics, ABoardBlurredPastFindingSaysItMayBeBlurred) {
  std::vector<NamedImage> photos = good_photos();
  cv::Mat smeared;
  cv::GaussianBlur(photos[0].image, smeared, cv::Size(0, 0), 25.0);
  photos.push_back({"smeared.png", smeared});
  const IntrinsicsResult result = calibrate_intrinsics(photos, options());
  const auto& report = report_named(result, "smeared.png");
  EXPECT_EQ(report.verdict, ImageVerdict::board_not_found) << report.reason;
  EXPECT_THAT(report.reason, HasSubstr("board not found"));
  EXPECT_THAT(report.reason, HasSubstr("the photo may be blurred: Laplacian variance"));
}

TEST(Intrinsics, SharpPhotosPassTheBlurCheckWithRoomToSpare) {
  const IntrinsicsResult result = calibrate_intrinsics(good_photos(), options());
  for (const auto& report : result.images) {
    ASSERT_TRUE(report.sharpness.has_value());
    EXPECT_GT(*report.sharpness, 3.0 * options().min_sharpness) << report.name;
  }
}

TEST(Intrinsics, FlagsAPhotoFarAboveTheRest) {
  // One photo from a different lens: the shared model cannot fit it.
  std::vector<NamedImage> photos = good_photos();
  SyntheticCamera other;
  other.distortion = {0.6, 0.0, 0.0, 0.0, 0.0};
  const BoardPose pose = standard_poses()[8];  // near a corner, where k1 tells
  photos.push_back({"other_lens.png", render_chessboard(other, kBoard, pose)});
  const IntrinsicsResult result = calibrate_intrinsics(photos, options());
  const auto& odd = report_named(result, "other_lens.png");
  EXPECT_EQ(odd.verdict, ImageVerdict::used);
  EXPECT_TRUE(odd.outlier) << *odd.reprojection_rms_px;
  EXPECT_GT(*odd.reprojection_rms_px, 1.0);
  EXPECT_FALSE(report_named(result, "pose0.png").outlier);
}

TEST(Intrinsics, TakesColourPhotosToo) {
  std::vector<NamedImage> photos;
  for (const auto& photo : good_photos()) {
    cv::Mat colour;
    cv::cvtColor(photo.image, colour, cv::COLOR_GRAY2BGR);
    photos.push_back({photo.name, colour});
  }
  const IntrinsicsResult result = calibrate_intrinsics(photos, options());
  EXPECT_NEAR(result.fx_px, SyntheticCamera{}.fx_px, 0.01 * SyntheticCamera{}.fx_px);
}

TEST(Intrinsics, RefusesTooFewUsablePhotos) {
  std::vector<NamedImage> photos(good_photos().begin(), good_photos().begin() + 4);
  photos.push_back({"wall.png", scene_without_board()});
  try {
    calibrate_intrinsics(photos, options());
    FAIL() << "calibrated from 4 usable photos";
  } catch (const IntrinsicsError& error) {
    EXPECT_THAT(error.what(), HasSubstr("only 4 of 5 photos are usable, at least 5 are needed"));
    EXPECT_THAT(error.what(), HasSubstr("wall.png: board not found"));
  }
}

TEST(Intrinsics, RefusesABadBoard) {
  IntrinsicsOptions square = options();
  square.board = {6, 6, 0.025};
  EXPECT_THROW(calibrate_intrinsics(good_photos(), square), IntrinsicsError);
  IntrinsicsOptions flat = options();
  flat.board.square_m = 0.0;
  EXPECT_THROW(calibrate_intrinsics(good_photos(), flat), IntrinsicsError);
  EXPECT_THROW(calibrate_intrinsics({}, options()), IntrinsicsError);
}

TEST(Intrinsics, ParsesTheBoardSize) {
  EXPECT_EQ(parse_board_size("9x6"), (std::array<int, 2>{9, 6}));
  EXPECT_EQ(parse_board_size("10X7"), (std::array<int, 2>{10, 7}));
  EXPECT_FALSE(parse_board_size("9"));
  EXPECT_FALSE(parse_board_size("9x"));
  EXPECT_FALSE(parse_board_size("x6"));
  EXPECT_FALSE(parse_board_size("9x6x2"));
  EXPECT_FALSE(parse_board_size("1x6"));
  EXPECT_FALSE(parse_board_size("-9x6"));
}

TEST(Intrinsics, TheFragmentIsTheCameraTable) {
  const IntrinsicsResult result = calibrate_intrinsics(good_photos(), options());
  const toml::table fragment = toml::parse(camera_config_fragment(result));
  const auto camera = fragment["camera"];
  EXPECT_EQ(camera["width_px"].value<int>(), 640);
  EXPECT_EQ(camera["height_px"].value<int>(), 480);
  EXPECT_NEAR(*camera["fx_px"].value<double>(), result.fx_px, 1e-3);
  EXPECT_NEAR(*camera["cy_px"].value<double>(), result.cy_px, 1e-3);
  const toml::array* distortion = camera["distortion"].as_array();
  ASSERT_NE(distortion, nullptr);
  ASSERT_EQ(distortion->size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    ASSERT_TRUE((*distortion)[i].is_floating_point()) << i;
    EXPECT_NEAR(*(*distortion)[i].value<double>(), result.distortion[i], 1e-7);
  }
}

TEST(Intrinsics, ReadsTheDirectoryByName) {
  const auto directory = std::filesystem::temp_directory_path() /
                         ("firetrack_intrinsics_read_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  cv::imwrite((directory / "b.png").string(), good_photos()[0].image);
  cv::imwrite((directory / "a.png").string(), good_photos()[1].image);
  std::ofstream(directory / "c.jpg") << "not a picture";
  std::ofstream(directory / "notes.txt") << "ignored";
  const auto photos = read_image_directory(directory);
  ASSERT_EQ(photos.size(), 3u);
  EXPECT_EQ(photos[0].name, "a.png");
  EXPECT_EQ(photos[1].name, "b.png");
  EXPECT_EQ(photos[2].name, "c.jpg");
  EXPECT_EQ(photos[0].image.size(), cv::Size(640, 480));
  EXPECT_EQ(photos[0].image.channels(), 1);
  EXPECT_TRUE(photos[2].image.empty());
  std::filesystem::remove_all(directory);
  EXPECT_THROW(read_image_directory(directory), IntrinsicsError);
}

}  // namespace
