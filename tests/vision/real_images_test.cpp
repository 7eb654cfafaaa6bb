// The detectors on real photographs and video frames (issue 18.2): the
// set in ../shared/real-images (README.md there names each image's source
// and licence; labels.json holds the labels, by eye or from the dataset).
// The folder stays outside the repository; CMake's
// FIRETRACK_REAL_IMAGES_DIR says where it is. docs/vision.md gives the
// figures case by case and what one image cannot show.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "firetrack/vision/flame_detector.hpp"
#include "firetrack/vision/flame_tracker.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace firetrack::vision;

cv::Point2d point_of(const json& pair) { return {pair[0].get<double>(), pair[1].get<double>()}; }

double distance_to_trace(const cv::Point2d& point, const std::vector<cv::Point2d>& trace) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const cv::Point2d& p : trace) nearest = std::min(nearest, cv::norm(p - point));
  return nearest;
}

class RealImages : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = FIRETRACK_REAL_IMAGES_DIR;
    if (!fs::exists(folder_ / "labels.json")) {
      GTEST_SKIP() << "the real images are not at " << folder_
                   << " (configure with -DFIRETRACK_REAL_IMAGES_DIR=/path/to/real-images)";
    }
    std::ifstream file(folder_ / "labels.json");
    labels_ = json::parse(file);
  }

  const json& jet_label(const std::string& file) const {
    for (const json& jet : labels_.at("jets")) {
      if (jet.at("file") == file) return jet;
    }
    throw std::runtime_error("labels.json has no jet " + file);
  }

  cv::Mat image(const std::string& file) const {
    cv::Mat frame = cv::imread((folder_ / file).string(), cv::IMREAD_COLOR);
    if (frame.empty()) throw std::runtime_error("cannot read " + (folder_ / file).string());
    return frame;
  }

  fs::path folder_;
  json labels_;
};

// A garden hose's jet from just behind the nozzle, leaving the top edge:
// a jet, followed along its labelled path, with its landing out of view.
TEST_F(RealImages, HoseJetLeavingTheFrameIsAJetWithNoLandingInView) {
  const std::string file = "jets/jet_hose_pov_lawn_down.png";
  const json& label = jet_label(file);
  ASSERT_TRUE(label.at("landing").is_null());
  LandingPointDetector detector;
  JetDetection detection;
  detector.detect(image(file), point_of(label.at("nozzle")), detection);
  EXPECT_TRUE(detection.jet_found);
  EXPECT_FALSE(detection.found);
  EXPECT_TRUE(detection.landing_out_of_view);
  EXPECT_LE(cv::norm(detection.exit_px - point_of(label.at("exit_point"))), 10.0)
      << "exit (" << detection.exit_px.x << ", " << detection.exit_px.y << ")";
  for (const json& path_point : label.at("path_pts")) {
    EXPECT_LE(distance_to_trace(point_of(path_point), detection.points), 8.0)
        << "labelled path point " << path_point.dump();
  }
}

// A stream from behind two firefighters onto a burning roof, white against
// smoke: its region joins the smoke's, so the trace along its own direction
// follows it; where its water ends lies within 25 px of the labelled
// impact. One image has no water-off reference, so no splash check passes
// and no landing point is reported found (docs/vision.md).
TEST_F(RealImages, RoofStreamEndsWithin25PxOfItsLabelledImpact) {
  const std::string file = "jets/jet_firefighters_apartment_roof.png";
  const json& label = jet_label(file);
  LandingPointDetector detector;
  JetDetection detection;
  detector.detect(image(file), point_of(label.at("nozzle")), detection);
  EXPECT_TRUE(detection.jet_found);
  EXPECT_FALSE(detection.landing_out_of_view);
  const double error_px = cv::norm(detection.landing_px - point_of(label.at("landing")));
  EXPECT_LE(error_px, 25.0) << "water's end (" << detection.landing_px.x << ", "
                            << detection.landing_px.y << ")";
  for (const json& path_point : label.at("path_pts")) {
    EXPECT_LE(distance_to_trace(point_of(path_point), detection.points), 12.0)
        << "labelled path point " << path_point.dump();
  }
}

bool inside_box(const cv::Point2d& point, const json& box) {
  return point.x >= box[0].get<double>() && point.y >= box[1].get<double>() &&
         point.x <= box[2].get<double>() && point.y <= box[3].get<double>();
}

// Ten consecutive frames of a burning doll house: the flame tracker
// confirms the flames over time, each confirmed track's centre inside one of
// the dataset's labelled boxes.
TEST_F(RealImages, DollHouseFlamesAreConfirmedOverTheTenFrames) {
  const json& sequence = labels_.at("sequences").at(0);
  ASSERT_EQ(sequence.at("frames").size(), 10u);
  FlameDetector detector;
  FlameTracker tracker;
  FlameDetection detection;
  int confirmed_frames = 0;
  for (const json& frame_label : sequence.at("frames")) {
    const std::string file = frame_label.at("file");
    const cv::Mat frame = image(file);
    detector.detect(frame, detection);
    ASSERT_EQ(detection.verdict, FrameVerdict::usable) << file;
    tracker.update(detection, frame.size());
    int confirmed_in_a_box = 0;
    for (const TrackedFlame& flame : tracker.flames()) {
      if (!flame.confirmed || flame.frames_since_seen != 0) continue;
      const cv::Point2d centre = flame.latest.centroid_px;
      bool in_a_box = false;
      for (const json& box : frame_label.at("flames"))
        in_a_box |= inside_box(centre, box.at("bbox"));
      if (in_a_box) ++confirmed_in_a_box;
      std::cout << file << ": confirmed track " << flame.id << " centre (" << centre.x << ", "
                << centre.y << ") box " << flame.latest.bbox_px << (in_a_box ? " in" : " OUT")
                << " a labelled box\n";
    }
    if (confirmed_in_a_box > 0) ++confirmed_frames;
  }
  // Confirmation takes confirm_hits (5) frames: from the fifth frame on,
  // six frames.
  EXPECT_EQ(confirmed_frames, 6);
}

}  // namespace
