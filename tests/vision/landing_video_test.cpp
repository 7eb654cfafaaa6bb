// The landing point over a video against a water-off reference (issue
// 18.1), on small videos drawn by the test itself (jet_video_scene.hpp)
// and passed through MJPEG as a camera would send them.

#include "firetrack/vision/landing_video.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <opencv2/videoio.hpp>
#include <vector>

#include "jet_video_scene.hpp"

namespace {

namespace fs = std::filesystem;
using firetrack::test_scenes::JetVideoDrawer;
using firetrack::test_scenes::JetVideoFrame;
using namespace firetrack::vision;

const cv::Size kSize{640, 360};
const cv::Point2d kNozzle{300.0, 359.0};
constexpr int kWaterOff = 10;

// The frames through an MJPEG .avi and back.
std::vector<cv::Mat> through_mjpeg(const std::vector<cv::Mat>& frames, const std::string& name) {
  const fs::path file = fs::path(testing::TempDir()) / (name + std::to_string(::getpid()) + ".avi");
  {
    cv::VideoWriter writer(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, kSize,
                           true);
    EXPECT_TRUE(writer.isOpened());
    for (const cv::Mat& frame : frames) writer.write(frame);
  }
  std::vector<cv::Mat> decoded;
  cv::VideoCapture video(file.string(), cv::CAP_FFMPEG);
  for (cv::Mat frame; video.read(frame);) decoded.push_back(frame.clone());
  fs::remove(file);
  return decoded;
}

// Water off for kWaterOff frames, then the water on landing at `landings`.
std::vector<cv::Mat> jet_video(const std::vector<cv::Point2d>& ends, std::uint64_t seed,
                               const std::string& name) {
  JetVideoDrawer drawer(kSize, kNozzle, seed);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < kWaterOff; ++k) frames.push_back(drawer.draw({false, {}, 0.0}));
  for (const cv::Point2d& end : ends) frames.push_back(drawer.draw({true, end, 25.0}));
  return through_mjpeg(frames, name);
}

TEST(VideoLanding, LandingsFoundWithinOnePercentOfTheHeightAndTheWindowSettles) {
  std::vector<cv::Point2d> ends;
  for (int k = 0; k < 30; ++k) ends.push_back({360.0 + 0.5 * k, 140.0 + 0.3 * k});
  const std::vector<cv::Mat> frames = jet_video(ends, 7, "landing");
  ASSERT_EQ(frames.size(), ends.size() + kWaterOff);
  VideoLandingDetector detector({}, kNozzle);
  VideoLanding landing;
  std::vector<double> errors_px;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    detector.process(frames[k], landing);
    if (k < kWaterOff) {
      EXPECT_TRUE(landing.reference);
      continue;
    }
    const cv::Point2d truth = ends[k - kWaterOff];
    ASSERT_TRUE(landing.jet_found) << "frame " << k;
    ASSERT_TRUE(landing.landing_in_view) << "frame " << k;
    EXPECT_FALSE(landing.landing_out_of_view);
    errors_px.push_back(cv::norm(landing.landing_px - truth));
    EXPECT_LE(errors_px.back(), 0.02 * kSize.height)
        << "frame " << k << ": (" << landing.landing_px.x << ", " << landing.landing_px.y << ")";
    ASSERT_TRUE(landing.window_found);
    // The window lags a drifting landing by about half its length.
    EXPECT_LE(cv::norm(landing.window_landing_px - truth), 0.03 * kSize.height) << "frame " << k;
    EXPECT_LE(landing.window_spread_px, 0.02 * kSize.height) << "frame " << k;
  }
  std::sort(errors_px.begin(), errors_px.end());
  EXPECT_LE(errors_px[errors_px.size() / 2], 0.01 * kSize.height);
  std::cout << "landing error over " << errors_px.size() << " frames: median "
            << errors_px[errors_px.size() / 2] << " px, worst " << errors_px.back() << " px\n";
}

TEST(VideoLanding, JetLeavingTheTopEdgeIsAJetWithItsLandingOutOfView) {
  // The jet runs to a point 80 px above the frame: it leaves the top edge.
  const std::vector<cv::Point2d> ends(8, cv::Point2d{420.0, -80.0});
  const std::vector<cv::Mat> frames = jet_video(ends, 11, "leaving");
  VideoLandingDetector detector({}, kNozzle);
  VideoLanding landing;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    detector.process(frames[k], landing);
    if (k < kWaterOff) continue;
    EXPECT_TRUE(landing.jet_found) << "frame " << k;
    EXPECT_TRUE(landing.landing_out_of_view) << "frame " << k;
    EXPECT_FALSE(landing.landing_in_view) << "frame " << k;
    EXPECT_FALSE(landing.window_found) << "frame " << k;
    EXPECT_LE(landing.exit_px.y, 3.0) << "frame " << k;
  }
}

TEST(VideoLanding, NoJetOnFramesWithTheWaterOff) {
  JetVideoDrawer drawer(kSize, kNozzle, 5);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 30; ++k) frames.push_back(drawer.draw({false, {}, 0.0}));
  frames = through_mjpeg(frames, "dry");
  VideoLandingDetector detector({}, kNozzle);
  VideoLanding landing;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    detector.process(frames[k], landing);
    EXPECT_FALSE(landing.jet_found) << "frame " << k;
    EXPECT_FALSE(landing.landing_in_view) << "frame " << k;
  }
}

TEST(VideoLanding, ReferenceIsThePerPixelMedian) {
  // A bright blob crossing one of the three reference frames stays out.
  VideoLandingParams params;
  params.reference_frames = 3;
  VideoLandingDetector detector(params, {5.0, 5.0});
  VideoLanding landing;
  cv::Mat plain(20, 20, CV_8UC1, cv::Scalar(80));
  cv::Mat crossed = plain.clone();
  crossed(cv::Rect(8, 8, 4, 4)).setTo(250);
  detector.process(plain, landing);
  detector.process(crossed, landing);
  EXPECT_TRUE(detector.reference().empty());
  detector.process(plain, landing);
  ASSERT_FALSE(detector.reference().empty());
  EXPECT_EQ(detector.reference().at<uchar>(9, 9), 80);
  EXPECT_THROW(detector.process(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), landing),
               std::invalid_argument);
}

// Noisy grass-coloured ground, blurred as a lens would, for the two scenes
// of a stream down column 330 into a splash at (330, 200) below.
cv::Mat noisy_ground(cv::RNG& random) {
  cv::Mat ground(kSize, CV_8UC3);
  random.fill(ground, cv::RNG::NORMAL, cv::Scalar(80, 110, 90), cv::Scalar(6, 6, 6));
  cv::GaussianBlur(ground, ground, {5, 5}, 1.5);
  return ground;
}

// The water's mask: the stream from the top edge to row 170, `drops`
// droplets falling from there to `drops_to_row`, and the splash, an ellipse
// of half axes `splash_px` about (330, 200).
cv::Mat stream_into_splash(cv::RNG& random, int drops, double drops_to_row, cv::Size splash_px) {
  cv::Mat mask(kSize, CV_8UC1, cv::Scalar(0));
  cv::line(mask, {330, 0}, {330, 170}, cv::Scalar(255), 3);
  for (int drop = 0; drop < drops; ++drop) {
    const cv::Point centre(cvRound(330.0 + random.gaussian(2.5)),
                           cvRound(random.uniform(170.0, drops_to_row)));
    cv::circle(mask, centre, 1, cv::Scalar(255), cv::FILLED);
  }
  cv::ellipse(mask, cv::Point(330, 200), splash_px, 0.0, 0.0, 360.0, cv::Scalar(255), cv::FILLED);
  return mask;
}

// The walk beyond the trace's end goes on while any pixel across its
// widening corridor is change. Past the splash, a few lone changed pixels
// (noise, an edge the reference does not quite match) carry it 60 px on;
// the splash is still the landing, not the place the walk stopped.
TEST(VideoLanding, LoneChangedPixelsBeyondTheSplashDoNotCarryTheLandingAway) {
  const cv::Point2d landing{330.0, 200.0};
  cv::RNG random(5);
  const cv::Mat ground = noisy_ground(random);
  VideoLandingParams params;
  params.reference_frames = 3;
  params.require_splash = true;
  VideoLandingDetector detector(params, {330.0, 0.0});
  VideoLanding landing_found;
  for (int k = 0; k < 3; ++k) detector.process(ground, landing_found);
  int within = 0;
  double farthest_walked_px = 0.0;
  for (int k = 0; k < 9; ++k) {
    cv::Mat frame = ground.clone();
    const cv::Mat mask = stream_into_splash(random, 40, 196.0, {14, 6});
    frame.setTo(cv::Scalar(225, 225, 220), mask);
    // One lone pixel every 9 rows, up to 20 px to either side.
    for (int row = 212; row <= 266; row += 9) {
      const int col = 330 + cvRound(random.uniform(-20.0, 20.0));
      frame.at<cv::Vec3b>(row, col) = cv::Vec3b(250, 250, 250);
      farthest_walked_px = row;
    }
    detector.process(frame, landing_found);
    ASSERT_TRUE(landing_found.jet_found) << k;
    if (landing_found.landing_in_view && cv::norm(landing_found.landing_px - landing) <= 3.0) {
      ++within;
    }
  }
  // The lone pixels lie farther beyond the splash than its search radius.
  EXPECT_GT(farthest_walked_px - landing.y, params.splash_radius_px_at_720p * kSize.height / 720.0);
  EXPECT_EQ(within, 9) << landing_found.landing_px;
}

}  // namespace

// A far landing, seen nearly edge on from behind the nozzle: the splash a
// flat ellipse 28 x 8 px, the stream coming down into it from above and
// breaking into a column of droplets over its last 30 px. That water is
// still in the air and projects onto ground beyond the landing: the
// landing is the splash's middle, not the middle of all the change there.
TEST(VideoLanding, AFarSplashIsItsWideMiddleNotPulledUpTheFallingDroplets) {
  const cv::Point2d landing{330.0, 200.0};
  cv::RNG random(21);
  const cv::Mat ground = noisy_ground(random);
  VideoLandingParams params;
  params.reference_frames = 3;
  params.require_splash = true;
  VideoLandingDetector detector(params, {330.0, 0.0});
  VideoLanding landing_found;
  for (int k = 0; k < 3; ++k) detector.process(ground, landing_found);
  cv::Mat water_mask(kSize, CV_8UC1, cv::Scalar(0));
  int within = 0;
  for (int k = 0; k < 9; ++k) {
    cv::Mat frame = ground.clone();
    const cv::Mat mask = stream_into_splash(random, 70, 200.0, {14, 4});
    frame.setTo(cv::Scalar(225, 225, 220), mask);
    water_mask = mask;
    detector.process(frame, landing_found);
    ASSERT_TRUE(landing_found.jet_found) << k;
    if (landing_found.landing_in_view && cv::norm(landing_found.landing_px - landing) <= 2.0) {
      ++within;
    }
  }
  // The scene fools a centroid of the water near the landing: that of the
  // drawn water within the splash's search radius lies well upstream.
  const cv::Rect near(330 - 24, 200 - 24, 49, 29);
  const cv::Moments moments = cv::moments(water_mask(near), true);
  EXPECT_LT(moments.m01 / moments.m00 + near.y, landing.y - 4.0);
  EXPECT_EQ(within, 9);
  ASSERT_TRUE(landing_found.window_found);
  EXPECT_LT(cv::norm(landing_found.window_landing_px - landing), 1.5)
      << landing_found.window_landing_px;
}
