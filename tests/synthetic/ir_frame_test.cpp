// IR-filter frames: dim background, flames bright and flickering at the tip
// with their base fixed, daylight distractors faint, hot objects steady.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/synthetic/synthetic_frames.hpp"
#include "frame_measures.hpp"

namespace {

using firetrack::synthetic::Distractor;
using firetrack::synthetic::DistractorKind;
using firetrack::synthetic::Flame;
using firetrack::synthetic::IrFrameTruth;
using firetrack::synthetic::IrScene;
using firetrack::synthetic::render_ir_frame;
namespace m = firetrack::synthetic::test;

Flame make_flame(cv::Point2d base, double width, double height, double flicker) {
  Flame f;
  f.base_centre_px = base;
  f.width_px = width;
  f.height_px = height;
  f.flicker = flicker;
  return f;
}

IrScene one_flame_scene(const Flame& flame) {
  IrScene scene;
  scene.flames = {flame};
  return scene;
}

// Pixels at least half way from the background level to the peak.
cv::Mat half_peak_mask(const cv::Mat& frame, const IrScene& scene, const Flame& flame) {
  return m::bright_mask(
      frame, scene.background_level + 0.5 * (flame.peak_intensity - scene.background_level));
}

double mean_of(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

TEST(SyntheticIrFrame, HasTheSceneSizeAndIsSingleChannel8Bit) {
  IrScene scene;
  scene.size = {640, 480};
  const cv::Mat frame = render_ir_frame(scene, 0, 1);
  EXPECT_EQ(frame.type(), CV_8UC1);
  EXPECT_EQ(frame.size(), cv::Size(640, 480));
  scene.size = {1280, 720};
  EXPECT_EQ(render_ir_frame(scene, 0, 1).size(), cv::Size(1280, 720));
}

TEST(SyntheticIrFrame, SameInputsGiveIdenticalBytesAndTheSeedChangesThem) {
  IrScene scene = one_flame_scene(make_flame({400.0, 500.0}, 40.0, 60.0, 0.5));
  scene.distractors = {{DistractorKind::car, {900.0, 300.0}, 200.0}};
  scene.imaging.noise_sigma = 3.0;
  const cv::Mat a = render_ir_frame(scene, 17, 42);
  const cv::Mat b = render_ir_frame(scene, 17, 42);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  const cv::Mat other_seed = render_ir_frame(scene, 17, 43);
  EXPECT_GT(cv::norm(a, other_seed, cv::NORM_L1), 1000.0);
  const cv::Mat other_frame = render_ir_frame(scene, 18, 42);
  EXPECT_GT(cv::norm(a, other_frame, cv::NORM_L1), 1000.0);
}

TEST(SyntheticIrFrame, BackgroundIsDimWithLowContrastTexture) {
  IrScene scene;
  scene.background_level = 18.0;
  const cv::Mat frame = render_ir_frame(scene, 0, 5);
  cv::Scalar mean;
  cv::Scalar sigma;
  cv::meanStdDev(frame, mean, sigma);
  EXPECT_NEAR(mean[0], 18.0, 3.0);
  EXPECT_GT(sigma[0], 0.5);  // textured, not flat
  EXPECT_LT(sigma[0], 5.0);  // but low contrast
  double lo = 0.0;
  double hi = 0.0;
  cv::minMaxLoc(frame, &lo, &hi);
  EXPECT_LT(hi, 40.0);
  // The texture is large-scale: neighbouring pixels are alike.
  cv::Mat shifted;
  cv::absdiff(frame(cv::Rect(0, 0, 1279, 720)), frame(cv::Rect(1, 0, 1279, 720)), shifted);
  EXPECT_LT(cv::mean(shifted)[0], sigma[0]);
}

TEST(SyntheticIrFrame, TruthHasOneFlameEachInSceneOrder) {
  IrScene scene;
  scene.flames = {make_flame({300.0, 400.0}, 30.0, 40.0, 0.3),
                  make_flame({900.0, 600.0}, 60.0, 90.0, 0.3)};
  IrFrameTruth truth;
  render_ir_frame(scene, 3, 9, &truth);
  ASSERT_EQ(truth.flames.size(), 2U);
  EXPECT_EQ(truth.flames[0].base_centre_px, scene.flames[0].base_centre_px);
  EXPECT_EQ(truth.flames[1].base_centre_px, scene.flames[1].base_centre_px);
  EXPECT_TRUE(cv::Rect(0, 300, 600, 120).contains(truth.flames[0].bbox_px.tl()));
  EXPECT_TRUE(cv::Rect(800, 400, 200, 220).contains(truth.flames[1].bbox_px.tl()));
}

// The flame's lowest bright rows are its base row, centred on the base.
TEST(SyntheticIrFrame, TruthBaseCentreIsTheBottomCentreOfTheBrightRegion) {
  const std::vector<Flame> flames = {make_flame({640.0, 500.0}, 30.0, 40.0, 0.3),
                                     make_flame({211.3, 333.7}, 80.0, 120.0, 0.8),
                                     make_flame({1000.5, 650.2}, 14.0, 20.0, 1.0)};
  for (const Flame& flame : flames) {
    const IrScene scene = one_flame_scene(flame);
    for (int frame_index = 0; frame_index < 40; frame_index += 3) {
      IrFrameTruth truth;
      const cv::Mat frame = render_ir_frame(scene, frame_index, 7, &truth);
      ASSERT_EQ(truth.flames.size(), 1U);
      const cv::Mat mask = half_peak_mask(frame, scene, flame);
      const m::MaskExtent e = m::extent_of(mask);
      ASSERT_GT(e.count, 0);
      EXPECT_NEAR(e.bottom, truth.flames[0].base_centre_px.y, 1.5) << "frame " << frame_index;
      EXPECT_NEAR(e.base_centre_x(mask, 2), truth.flames[0].base_centre_px.x, 1.5)
          << "frame " << frame_index;
      // The rendered extent is the truth's bbox.
      const cv::Rect box = truth.flames[0].bbox_px;
      EXPECT_NEAR(e.bbox.x, box.x, 2.0);
      EXPECT_NEAR(e.bbox.y, box.y, 2.0);
      EXPECT_NEAR(e.bbox.br().x, box.br().x, 2.0);
      EXPECT_NEAR(e.bbox.br().y, box.br().y, 2.0);
    }
  }
}

TEST(SyntheticIrFrame, FlameIsWideAtTheBaseNarrowingToATipHeightAbove) {
  const Flame flame = make_flame({640.0, 600.0}, 60.0, 100.0, 0.0);
  const IrScene scene = one_flame_scene(flame);
  IrFrameTruth truth;
  const cv::Mat frame = render_ir_frame(scene, 0, 11, &truth);
  const cv::Mat mask = half_peak_mask(frame, scene, flame);
  const m::MaskExtent e = m::extent_of(mask);
  EXPECT_NEAR(m::row_width(mask, 600), 60.0, 3.0);
  EXPECT_NEAR(truth.flames[0].height_px, 100.0, 1e-9);  // steady: the rest height
  EXPECT_NEAR(600 - e.top, 100.0, 4.0);
  // Narrowing: half way up it is narrower than at the base, near the tip far narrower.
  EXPECT_LT(m::row_width(mask, 550), 55);
  EXPECT_LT(m::row_width(mask, 520), 30);
  EXPECT_LT(m::row_width(mask, 510), 18);
  // Taller than wide, filling a good share of its box: a tongue, not a line or a ring.
  EXPECT_GT(e.bbox.height, e.bbox.width);
  EXPECT_GT(e.count, 0.4 * e.bbox.area());
}

TEST(SyntheticIrFrame, FlameCoreReachesPeakWithASofterGlowAround) {
  const Flame flame = make_flame({640.0, 500.0}, 50.0, 70.0, 0.0);
  const IrScene scene = one_flame_scene(flame);
  const cv::Mat frame = render_ir_frame(scene, 0, 3);
  double lo = 0.0;
  double hi = 0.0;
  cv::minMaxLoc(frame, &lo, &hi);
  EXPECT_NEAR(hi, flame.peak_intensity, 6.0);
  // The glow: just outside the body, well above the background but far below the core.
  const double beside = frame.at<std::uint8_t>(480, 640 + 25 + 6);
  EXPECT_GT(beside, scene.background_level + 8.0);
  EXPECT_LT(beside, 0.5 * flame.peak_intensity);
  const double far = frame.at<std::uint8_t>(480, 640 + 25 + 60);
  EXPECT_LT(far, scene.background_level + 6.0);
}

TEST(SyntheticIrFrame, FlickerChangesHeightAreaAndBrightnessButNotTheBase) {
  const Flame flame = make_flame({640.0, 500.0}, 40.0, 60.0, 0.6);
  const IrScene scene = one_flame_scene(flame);
  std::vector<double> heights;
  std::vector<double> areas;
  std::vector<double> sums;
  std::vector<double> tip_x;
  for (int frame_index = 0; frame_index < 60; ++frame_index) {
    IrFrameTruth truth;
    const cv::Mat frame = render_ir_frame(scene, frame_index, 21, &truth);
    const cv::Mat mask = half_peak_mask(frame, scene, flame);
    const m::MaskExtent e = m::extent_of(mask);
    heights.push_back(truth.flames[0].height_px);
    areas.push_back(e.count);
    sums.push_back(cv::sum(frame(truth.flames[0].bbox_px))[0]);
    std::vector<int> top_cols;
    for (int x = 0; x < mask.cols; ++x) {
      if (mask.at<std::uint8_t>(e.top, x) != 0) {
        top_cols.push_back(x);
      }
    }
    tip_x.push_back(top_cols.empty() ? 0.0 : top_cols[top_cols.size() / 2]);
    // The base stays put.
    EXPECT_NEAR(e.bottom, 500.0, 1.5);
    EXPECT_NEAR(e.base_centre_x(mask, 2), 640.0, 1.5);
    // Height varies within +-30% * flicker.
    EXPECT_LE(std::abs(truth.flames[0].height_px / 60.0 - 1.0), 0.3 * 0.6 + 1e-9);
  }
  const auto range = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return *hi - *lo;
  };
  EXPECT_GT(range(heights) / 60.0, 0.15);
  EXPECT_GT(range(areas) / mean_of(areas), 0.15);
  EXPECT_GT(range(sums) / mean_of(sums), 0.1);
  EXPECT_GT(range(tip_x), 4.0);  // the tip sways
  // Frame to frame, not only slowly: consecutive areas differ.
  int changed = 0;
  for (std::size_t i = 1; i < areas.size(); ++i) {
    changed += std::abs(areas[i] - areas[i - 1]) > 0.02 * mean_of(areas) ? 1 : 0;
  }
  EXPECT_GT(changed, 40);
}

TEST(SyntheticIrFrame, FlickerIsNotPeriodic) {
  const Flame flame = make_flame({640.0, 500.0}, 40.0, 60.0, 0.5);
  const IrScene scene = one_flame_scene(flame);
  std::vector<double> heights;
  for (int frame_index = 0; frame_index < 300; ++frame_index) {
    IrFrameTruth truth;
    render_ir_frame(scene, frame_index, 4, &truth);
    heights.push_back(truth.flames[0].height_px);
  }
  for (std::size_t period = 1; period <= 100; ++period) {
    double diff = 0.0;
    for (std::size_t i = 0; i + period < heights.size(); ++i) {
      diff += std::abs(heights[i + period] - heights[i]);
    }
    EXPECT_GT(diff / static_cast<double>(heights.size() - period), 0.5) << "period " << period;
  }
}

TEST(SyntheticIrFrame, SteadyFlameAndFlickerSeedDependence) {
  // flicker 0: the same image whatever the frame.
  const IrScene steady = one_flame_scene(make_flame({640.0, 500.0}, 40.0, 60.0, 0.0));
  EXPECT_EQ(cv::norm(render_ir_frame(steady, 0, 8), render_ir_frame(steady, 13, 8), cv::NORM_INF),
            0.0);
  // Two seeds flicker differently.
  const IrScene flickering = one_flame_scene(make_flame({640.0, 500.0}, 40.0, 60.0, 0.7));
  int different = 0;
  for (int frame_index = 0; frame_index < 10; ++frame_index) {
    IrFrameTruth a;
    IrFrameTruth b;
    render_ir_frame(flickering, frame_index, 1, &a);
    render_ir_frame(flickering, frame_index, 2, &b);
    different += std::abs(a.flames[0].height_px - b.flames[0].height_px) > 0.5 ? 1 : 0;
  }
  EXPECT_GE(different, 7);
}

TEST(SyntheticIrFrame, HotObjectIsBrightCompactRoundAndPerfectlySteady) {
  IrScene scene;
  scene.distractors = {{DistractorKind::hot_object, {500.0, 300.0}, 40.0}};
  const cv::Mat first = render_ir_frame(scene, 0, 6);
  for (const int frame_index : {1, 2, 7, 100, 1234}) {
    EXPECT_EQ(cv::norm(first, render_ir_frame(scene, frame_index, 6), cv::NORM_INF), 0.0)
        << "frame " << frame_index;
  }
  double hi = 0.0;
  cv::minMaxLoc(first, nullptr, &hi);
  EXPECT_NEAR(hi, 200.0, 10.0);
  const cv::Mat mask = m::bright_mask(first, 0.5 * (200.0 + scene.background_level));
  const m::MaskExtent e = m::extent_of(mask);
  EXPECT_NEAR(e.bbox.width, 40.0, 3.0);
  EXPECT_NEAR(e.bbox.height, 40.0, 3.0);
  EXPECT_NEAR(e.count, CV_PI * 20.0 * 20.0, 0.1 * CV_PI * 20.0 * 20.0);
}

TEST(SyntheticIrFrame, DaylightDistractorsAreFaintShapesFarBelowFlames) {
  for (const auto kind : {DistractorKind::sun_glare, DistractorKind::white_shirt,
                          DistractorKind::car, DistractorKind::puddle}) {
    IrScene scene;
    scene.distractors = {{kind, {640.0, 360.0}, 220.0}};
    scene.flames = {make_flame({200.0, 600.0}, 40.0, 60.0, 0.3)};
    const cv::Mat frame = render_ir_frame(scene, 0, 12);
    const cv::Mat around = frame(cv::Rect(640 - 220, 360 - 220, 440, 440));
    double hi = 0.0;
    cv::minMaxLoc(around, nullptr, &hi);
    EXPECT_LE(hi - scene.background_level, 40.0) << static_cast<int>(kind);
    // Rendered: visibly above the background somewhere.
    EXPECT_GE(hi - scene.background_level, 15.0) << static_cast<int>(kind);
    double flame_peak = 0.0;
    cv::minMaxLoc(frame(cv::Rect(140, 500, 120, 110)), nullptr, &flame_peak);
    EXPECT_GT(flame_peak, hi + 150.0);
    // And steady.
    const cv::Mat later = render_ir_frame(scene, 9, 12);
    EXPECT_EQ(cv::norm(around, later(cv::Rect(640 - 220, 360 - 220, 440, 440)), cv::NORM_INF), 0.0);
  }
}

TEST(SyntheticIrFrame, FlameAtTheImageEdgeIsClippedNotLost) {
  const Flame flame = make_flame({5.0, 40.0}, 40.0, 80.0, 0.5);
  const IrScene scene = one_flame_scene(flame);
  IrFrameTruth truth;
  const cv::Mat frame = render_ir_frame(scene, 2, 1, &truth);
  ASSERT_EQ(truth.flames.size(), 1U);
  EXPECT_EQ(truth.flames[0].bbox_px.x, 0);
  EXPECT_EQ(truth.flames[0].bbox_px.y, 0);
  EXPECT_GT(frame.at<std::uint8_t>(38, 5), 200);
  // Outside the image entirely: an empty box, nothing drawn.
  const IrScene outside = one_flame_scene(make_flame({-500.0, -500.0}, 40.0, 80.0, 0.5));
  IrFrameTruth none;
  const cv::Mat empty = render_ir_frame(outside, 2, 1, &none);
  EXPECT_TRUE(none.flames[0].bbox_px.empty());
  double hi = 0.0;
  cv::minMaxLoc(empty, nullptr, &hi);
  EXPECT_LT(hi, 40.0);
}

}  // namespace
