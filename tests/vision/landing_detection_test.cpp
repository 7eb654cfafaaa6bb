// The water jet's landing point on synthetic visible frames with known
// truth: within 1% of the image height on clean jets, 2% with distractors
// and noise, in any image direction, over many seed sets. A landing point
// the detector is not sure of is not reported (found false): every
// reported one must be within the limit, and at least 98% of the frames
// must have one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <random>
#include <string>

#include "firetrack/synthetic/synthetic_frames.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace firetrack::vision {
namespace {

using synthetic::Distractor;
using synthetic::DistractorKind;
using synthetic::Jet;
using synthetic::VisibleFrameTruth;
using synthetic::VisibleScene;

// A jet entering at `nozzle` and landing `length_px` away in `direction_deg`
// (image angle, 0 = +u, 90 = +v), with random width, brightness, bow, splash.
Jet random_jet(std::mt19937& rng, cv::Point2d nozzle, double direction_deg, double length_px) {
  std::uniform_real_distribution<double> width(4.0, 10.0);
  std::uniform_real_distribution<double> brightness(195.0, 230.0);
  std::uniform_real_distribution<double> bend(-25.0, 25.0);
  std::uniform_real_distribution<double> splash(12.0, 30.0);
  std::uniform_real_distribution<double> breakup(0.6, 0.85);
  Jet jet;
  jet.nozzle_px = nozzle;
  const double angle = direction_deg * CV_PI / 180.0;
  jet.landing_px = nozzle + length_px * cv::Point2d(std::cos(angle), std::sin(angle));
  jet.width_px = width(rng);
  jet.brightness = brightness(rng);
  jet.bend_px = bend(rng);
  jet.splash_radius_px = splash(rng);
  jet.breakup_fraction = breakup(rng);
  return jet;
}

// Where jets come from: the bottom edge going up (the usual mounting), the
// sides going across (scanned by columns), and the top going down.
struct Entry {
  cv::Point2d nozzle;
  double direction_deg;
};
std::vector<Entry> entries(cv::Size size) {
  const double w = size.width;
  const double h = size.height;
  return {{{0.47 * w, h - 1}, -90.0}, {{0.40 * w, h - 1}, -70.0}, {{0.60 * w, h - 1}, -115.0},
          {{0.0, 0.55 * h}, -10.0},   {{w - 1, 0.50 * h}, 185.0}, {{0.50 * w, 0.0}, 95.0},
          {{0.30 * w, h - 1}, -45.0}};
}

struct ErrorFigures {
  int frames = 0;
  int found = 0;
  int over_limit = 0;  // found, but farther than the limit
  double worst_px = 0.0;

  ErrorFigures& operator+=(const ErrorFigures& other) {
    frames += other.frames;
    found += other.found;
    over_limit += other.over_limit;
    worst_px = std::max(worst_px, other.worst_px);
    return *this;
  }
};

// One seed set: 6 rounds of the 7 entry directions.
ErrorFigures run_jets(bool with_distractors, double noise_sigma, std::uint64_t seed) {
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  LandingPointDetector detector;
  JetDetection detection;
  ErrorFigures figures;
  std::uniform_real_distribution<double> length_share(0.35, 0.6);
  for (int round = 0; round < 6; ++round) {
    for (const Entry& entry : entries({1280, 720})) {
      VisibleScene scene;
      const double span =
          std::abs(std::sin(entry.direction_deg * CV_PI / 180.0)) > 0.7 ? 720.0 : 1280.0;
      scene.jet = random_jet(rng, entry.nozzle, entry.direction_deg, length_share(rng) * span);
      scene.imaging.noise_sigma = noise_sigma;
      if (with_distractors) {
        const cv::Point2d along = scene.jet.landing_px - scene.jet.nozzle_px;
        const cv::Point2d side = cv::Point2d(-along.y, along.x) * (1.0 / cv::norm(along));
        // The fire burns beside the landing point, as it does while spraying.
        synthetic::Flame fire;
        fire.base_centre_px = scene.jet.landing_px + side * (scene.jet.splash_radius_px + 30.0);
        fire.width_px = 30.0;
        fire.height_px = 36.0;
        scene.flames = {fire};
        // Daylight distractors away from the jet's path.
        const cv::Point2d middle = 0.5 * (scene.jet.nozzle_px + scene.jet.landing_px);
        scene.distractors = {
            {DistractorKind::sun_glare, middle + side * 200.0, 150.0},
            {DistractorKind::puddle, middle - side * 180.0 + along * 0.3, 120.0},
            {DistractorKind::white_shirt, scene.jet.landing_px - side * 120.0, 90.0},
            {DistractorKind::car, middle + side * 330.0 - along * 0.2, 200.0},
        };
        scene.imaging.motion_blur_px = round % 2 == 0 ? 0.0 : 3.0;
      }
      VisibleFrameTruth truth;
      const cv::Mat frame = synthetic::render_visible_frame(scene, round, seed + round, &truth);
      detector.detect(frame, scene.jet.nozzle_px, detection);
      ++figures.frames;
      if (!detection.found) continue;
      ++figures.found;
      const double error_px = cv::norm(detection.landing_px - truth.landing_px);
      figures.worst_px = std::max(figures.worst_px, error_px);
      const double limit_px = (with_distractors ? 0.02 : 0.01) * frame.rows;
      if (error_px > limit_px) ++figures.over_limit;
      EXPECT_LE(error_px, limit_px)
          << "nozzle " << scene.jet.nozzle_px << " truth " << truth.landing_px << " found "
          << detection.landing_px << " confidence " << detection.confidence << " bend "
          << scene.jet.bend_px << " splash " << scene.jet.splash_radius_px << " width "
          << scene.jet.width_px << " brightness " << scene.jet.brightness << " breakup "
          << scene.jet.breakup_fraction << " frame " << round << " seed " << seed + round;
    }
  }
  return figures;
}

// Seed sets 100 apart (each uses its seed and the next 5), starting at the
// two the test began with.
constexpr int kSeedSets = 20;
constexpr double kMinFoundShare = 0.98;

ErrorFigures run_seed_sets(bool with_distractors, double noise_sigma, std::uint64_t first_seed) {
  ErrorFigures figures;
  for (int set = 0; set < kSeedSets; ++set) {
    figures +=
        run_jets(with_distractors, noise_sigma, first_seed + 100 * static_cast<std::uint64_t>(set));
  }
  return figures;
}

void expect_figures(const ErrorFigures& figures) {
  EXPECT_EQ(figures.over_limit, 0);
  EXPECT_GE(figures.found, kMinFoundShare * figures.frames)
      << figures.found << " of " << figures.frames << " frames found";
  ::testing::Test::RecordProperty("frames", std::to_string(figures.frames));
  ::testing::Test::RecordProperty("found", std::to_string(figures.found));
  ::testing::Test::RecordProperty("worst_landing_error_px", std::to_string(figures.worst_px));
}

TEST(LandingDetection, CleanJetsWithinOnePercentOfImageHeight) {
  expect_figures(run_seed_sets(false, 0.0, 1000));
}

TEST(LandingDetection, JetsAmongDistractorsAndNoiseWithinTwoPercent) {
  expect_figures(run_seed_sets(true, 3.0, 2000));
}

// A jet that runs out of the frame lands where the camera cannot see: no
// landing point, rather than the last water in view.
TEST(LandingDetection, JetLeavingTheFrameHasNoLandingPoint) {
  LandingPointDetector detector;
  JetDetection detection;
  std::mt19937 rng(7);
  int frames = 0;
  for (const Entry& entry : entries({1280, 720})) {
    for (int round = 0; round < 3; ++round) {
      VisibleScene scene;
      scene.jet = random_jet(rng, entry.nozzle, entry.direction_deg, 1600.0);
      VisibleFrameTruth truth;
      const cv::Mat frame = synthetic::render_visible_frame(scene, round, 300 + round, &truth);
      ASSERT_FALSE(cv::Rect(0, 0, frame.cols, frame.rows).contains(cv::Point(truth.landing_px)));
      detector.detect(frame, scene.jet.nozzle_px, detection);
      EXPECT_FALSE(detection.found)
          << "nozzle " << scene.jet.nozzle_px << " reported " << detection.landing_px
          << " confidence " << detection.confidence << " round " << round;
      EXPECT_LT(detection.confidence, detector.params().min_confidence);
      ++frames;
    }
  }
  EXPECT_EQ(frames, 21);
}

// A far jet, seen from behind its nozzle at the top edge: over the sky
// near its nozzle it is the sky's grey, and its water shows only from far
// down the frame. Drawn here by taking the jet's first part from the same
// frame without the jet. Its landing is found from where its water shows
// (by region or by the trace from the nozzle, nothing is found).
TEST(LandingDetection, FarJetWhoseWaterShowsOnlyFarFromItsNozzle) {
  std::mt19937 rng(31);
  LandingPointDetector detector;
  JetDetection detection;
  int found = 0;
  int frames = 0;
  for (const double direction_deg : {80.0, 90.0, 100.0}) {
    for (int round = 0; round < 2; ++round) {
      VisibleScene scene;
      scene.jet = random_jet(rng, {640.0, 0.0}, direction_deg, 560.0);
      scene.jet.width_px = 3.0 + round;
      scene.jet.bend_px = 0.0;
      VisibleFrameTruth truth;
      const std::uint64_t seed = 500 + static_cast<std::uint64_t>(frames);
      cv::Mat frame = synthetic::render_visible_frame(scene, 0, seed, &truth);
      VisibleScene dry = scene;
      dry.has_jet = false;
      const cv::Mat without_jet = synthetic::render_visible_frame(dry, 0, seed);
      // The jet's first 40 % (of the rows down to its landing) unseen.
      const int hidden_rows = static_cast<int>(0.4 * truth.landing_px.y);
      without_jet.rowRange(0, hidden_rows).copyTo(frame.rowRange(0, hidden_rows));
      ++frames;
      detector.detect(frame, scene.jet.nozzle_px, detection);
      if (!detection.found) continue;
      ++found;
      EXPECT_LT(cv::norm(detection.landing_px - truth.landing_px), 0.01 * frame.rows)
          << "direction " << direction_deg << " round " << round;
    }
  }
  EXPECT_EQ(frames, 6);
  EXPECT_GE(found, 5);
}

// A near jet: its splash lies closer to the nozzle than a jet's region
// must reach (min_length_fraction of the diagonal, 73 px at 1280x720), so
// its water and splash are one short blob at the nozzle. The splash that
// passes its checks is the evidence of the jet, and the stream's width is
// that of its narrow part, not of the splash it runs into.
TEST(LandingDetection, NearJetWhoseSplashIsCloseToItsNozzle) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> length(30.0, 45.0);
  std::uniform_real_distribution<double> splash(12.0, 16.0);
  LandingPointDetector detector;
  JetDetection detection;
  const double min_length_px = detector.params().min_length_fraction * std::hypot(1280.0, 720.0);
  int found = 0;
  int frames = 0;
  for (const Entry& entry : {Entry{{640.0, 0.0}, 90.0}, Entry{{600.0, 719.0}, -85.0}}) {
    for (int round = 0; round < 4; ++round) {
      VisibleScene scene;
      scene.jet = random_jet(rng, entry.nozzle, entry.direction_deg, length(rng));
      scene.jet.bend_px = 0.0;
      scene.jet.splash_radius_px = splash(rng);
      VisibleFrameTruth truth;
      const std::uint64_t seed = 700 + static_cast<std::uint64_t>(frames);
      const cv::Mat frame = synthetic::render_visible_frame(scene, round, seed, &truth);
      ASSERT_LT(cv::norm(truth.landing_px - scene.jet.nozzle_px) + scene.jet.splash_radius_px,
                min_length_px);
      ++frames;
      detector.detect(frame, scene.jet.nozzle_px, detection);
      if (!detection.found) continue;
      ++found;
      EXPECT_TRUE(detection.jet_found);
      EXPECT_EQ(detection.status, LandingStatus::landed);
      EXPECT_LT(cv::norm(detection.landing_px - truth.landing_px), 0.01 * frame.rows)
          << "nozzle " << scene.jet.nozzle_px << " truth " << truth.landing_px << " found "
          << detection.landing_px << " round " << round;
    }
  }
  // Measured: 6 of 8, all within 1 % of the height; the two missed have
  // their splash's disc against the nozzle's edge, with none of the
  // arriving stream in view (a splash without its stream is not reported).
  EXPECT_EQ(frames, 8);
  EXPECT_GE(found, 6);
}

TEST(LandingDetection, NoJetMeansNotFound) {
  VisibleScene scene;
  scene.has_jet = false;
  scene.imaging.noise_sigma = 3.0;
  scene.distractors = {{DistractorKind::sun_glare, {640.0, 500.0}, 160.0},
                       {DistractorKind::puddle, {600.0, 640.0}, 140.0}};
  LandingPointDetector detector;
  JetDetection detection;
  detector.detect(synthetic::render_visible_frame(scene, 0, 4), {640.0, 719.0}, detection);
  EXPECT_EQ(detection.verdict, FrameVerdict::usable);
  EXPECT_FALSE(detection.found);
  EXPECT_EQ(detection.status, LandingStatus::no_jet);
}

TEST(LandingDetection, ReportsTheFittedLineAndTheSplash) {
  VisibleScene scene;
  scene.jet.nozzle_px = {600.0, 719.0};
  scene.jet.landing_px = {640.0, 300.0};
  scene.jet.splash_radius_px = 24.0;
  VisibleFrameTruth truth;
  LandingPointDetector detector;
  JetDetection detection;
  detector.detect(synthetic::render_visible_frame(scene, 0, 8, &truth), scene.jet.nozzle_px,
                  detection);
  ASSERT_TRUE(detection.found);
  EXPECT_TRUE(detection.scanned_by_rows);
  // u = a0 + a1 v through the nozzle and toward the landing point.
  EXPECT_NEAR(detection.a0 + detection.a1 * 719.0, 600.0, 4.0);
  EXPECT_NEAR(detection.a1, (640.0 - 600.0) / (300.0 - 719.0), 0.05);
  EXPECT_NEAR(detection.splash_radius_px, 24.0, 6.0);
  EXPECT_GT(detection.confidence, 0.5);
  EXPECT_EQ(detection.status, LandingStatus::landed);
  ASSERT_FALSE(detection.points.empty());
  EXPECT_NEAR(detection.points.front().y, 719.0, 1.0);
}

// A copy, or a detector assigned another, keeps that one's parameters and
// detects as it does, with buffers of its own.
TEST(LandingDetection, ACopyDetectsAsItsOriginal) {
  VisibleScene scene;
  scene.jet.nozzle_px = {600.0, 719.0};
  scene.jet.landing_px = {640.0, 300.0};
  const cv::Mat frame = synthetic::render_visible_frame(scene, 0, 8);
  LandingDetectorParams strict_params;
  strict_params.max_splash_radius_px_at_720p = 1.0;  // no real splash passes
  const LandingPointDetector strict(strict_params);
  LandingPointDetector lenient;
  JetDetection from_lenient;
  lenient.detect(frame, scene.jet.nozzle_px, from_lenient);
  ASSERT_TRUE(from_lenient.found);

  LandingPointDetector copy(strict);
  EXPECT_EQ(copy.params().max_splash_radius_px_at_720p, 1.0);
  JetDetection detection;
  copy.detect(frame, scene.jet.nozzle_px, detection);
  EXPECT_FALSE(detection.found);
  copy = lenient;
  copy.detect(frame, scene.jet.nozzle_px, detection);
  ASSERT_TRUE(detection.found);
  EXPECT_EQ(detection.landing_px, from_lenient.landing_px);
  EXPECT_EQ(detection.points, from_lenient.points);
}

// The trace's first window is ± window_half_width_px_at_720p about the
// nozzle pixel, scaled with the rows: at 1080p and the configuration's
// largest value (30) that is ± 45 px, 91 samples. A jet 40 px from the
// nozzle pixel is inside it on either side. The window was once cut at 64
// samples, which dropped its right side: a jet to the right of the nozzle
// pixel went unseen.
TEST(LandingDetection, TheTraceWindowIsAsWideAsConfiguredAt1080p) {
  LandingDetectorParams params;
  params.window_half_width_px_at_720p = 30;
  LandingPointDetector detector(params);
  VisibleScene scene;
  scene.size = {1920, 1080};
  scene.jet.nozzle_px = {900.0, 1079.0};
  scene.jet.landing_px = {980.0, 480.0};
  scene.jet.width_px = 9.0;
  scene.jet.splash_radius_px = 30.0;
  scene.imaging.noise_sigma = 2.0;
  for (const std::uint64_t seed : {21, 22, 23, 24, 25}) {
    VisibleFrameTruth truth;
    const cv::Mat frame = synthetic::render_visible_frame(scene, 0, seed, &truth);
    for (const double nozzle_offset_px : {-40.0, 40.0}) {
      JetDetection detection;
      detector.detect(frame, scene.jet.nozzle_px + cv::Point2d(nozzle_offset_px, 0.0), detection);
      EXPECT_TRUE(detection.found)
          << "nozzle pixel " << nozzle_offset_px << " px off the jet, seed " << seed << ", status "
          << static_cast<int>(detection.status);
      if (!detection.found) continue;
      // The trace starts on the jet, not at the nozzle pixel.
      EXPECT_NEAR(detection.points.front().x, scene.jet.nozzle_px.x, 3.0) << nozzle_offset_px;
      EXPECT_LE(cv::norm(detection.landing_px - truth.landing_px), 0.01 * frame.rows)
          << nozzle_offset_px;
    }
  }
}

// The splash's radius search sums rings 0 to 3 for the centre; where its
// reach was shorter (a frame a few rows high, or a small
// max_splash_radius_px_at_720p) it read past its ring buffers. Found by the
// landing_detector fuzz target; its input is this 257x5 frame, water along
// the top row from the nozzle at (0, 0). The read is caught under ASan and
// _GLIBCXX_ASSERTIONS (the asan and fuzz presets).
TEST(LandingDetection, SplashSearchOfAShortReachStaysInsideItsRings) {
  const std::uint8_t top_row[] = {2,   91, 169, 120, 200, 90, 56,  200, 90, 120, 200, 90, 120,
                                  200, 48, 90,  64,  42,  90, 120, 200, 90, 120, 200, 90};
  cv::Mat frame(5, 257, CV_8UC1, cv::Scalar(0));
  std::copy(std::begin(top_row), std::end(top_row), frame.ptr<std::uint8_t>(0));
  LandingDetectorParams params;
  params.reduction = 1;
  LandingPointDetector detector(params);
  JetDetection detection;
  detector.detect(frame, {0.0, 0.0}, detection);
  EXPECT_FALSE(detection.found);

  // The same search at 720p, with the smallest splash radius allowed to be
  // a pixel: nothing of the size of a real splash passes.
  VisibleScene scene;
  scene.jet.nozzle_px = {600.0, 719.0};
  scene.jet.landing_px = {640.0, 300.0};
  params = LandingDetectorParams{};
  params.max_splash_radius_px_at_720p = 1.0;
  LandingPointDetector strict(params);
  strict.detect(synthetic::render_visible_frame(scene, 0, 8), scene.jet.nozzle_px, detection);
  EXPECT_FALSE(detection.found);
}

}  // namespace
}  // namespace firetrack::vision
