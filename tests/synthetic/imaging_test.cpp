// Sensor effects: Gaussian noise of the requested sigma, exposure gain with
// clipping, horizontal motion blur; and the render time.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "firetrack/synthetic/synthetic_frames.hpp"
#include "frame_measures.hpp"

namespace {

using firetrack::synthetic::DistractorKind;
using firetrack::synthetic::Flame;
using firetrack::synthetic::IrScene;
using firetrack::synthetic::render_ir_frame;
using firetrack::synthetic::render_visible_frame;
using firetrack::synthetic::VisibleScene;
namespace m = firetrack::synthetic::test;

IrScene flame_scene() {
  IrScene scene;
  Flame flame;
  flame.base_centre_px = {640.0, 500.0};
  flame.width_px = 50.0;
  flame.height_px = 70.0;
  flame.flicker = 0.0;
  scene.flames = {flame};
  return scene;
}

VisibleScene full_visible_scene() {
  VisibleScene scene;
  scene.jet.nozzle_px = {620.0, 719.0};
  scene.jet.landing_px = {700.0, 260.0};
  scene.distractors = {{DistractorKind::sun_glare, {200.0, 550.0}, 150.0},
                       {DistractorKind::white_shirt, {330.0, 300.0}, 150.0},
                       {DistractorKind::car, {1040.0, 190.0}, 260.0},
                       {DistractorKind::puddle, {900.0, 600.0}, 200.0},
                       {DistractorKind::hot_object, {1120.0, 470.0}, 60.0}};
  Flame flame;
  flame.base_centre_px = {800.0, 330.0};
  flame.width_px = 60.0;
  flame.height_px = 80.0;
  scene.flames = {flame};
  return scene;
}

TEST(SyntheticImaging, NoiseHasTheRequestedSigmaAndChangesEachFrame) {
  IrScene scene;
  scene.background_level = 60.0;  // away from clipping at 0
  const cv::Mat clean = render_ir_frame(scene, 0, 3);
  scene.imaging.noise_sigma = 5.0;
  const cv::Mat noisy = render_ir_frame(scene, 0, 3);
  cv::Mat diff;
  cv::subtract(noisy, clean, diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar sigma;
  cv::meanStdDev(diff, mean, sigma);
  EXPECT_NEAR(mean[0], 0.0, 0.2);
  EXPECT_NEAR(sigma[0], 5.0, 0.4);
  // Independent from pixel to pixel.
  cv::Mat a = diff(cv::Rect(0, 0, 1279, 720));
  cv::Mat b = diff(cv::Rect(1, 0, 1279, 720));
  const double correlation = cv::mean(a.mul(b))[0] / (sigma[0] * sigma[0]);
  EXPECT_LT(std::abs(correlation), 0.05);
  // Another frame, another noise; the same frame, the same noise.
  EXPECT_GT(cv::norm(noisy, render_ir_frame(scene, 1, 3), cv::NORM_L1), 1e5);
  EXPECT_EQ(cv::norm(noisy, render_ir_frame(scene, 0, 3), cv::NORM_INF), 0.0);
  // Without noise, frames of a steady scene are identical.
  scene.imaging.noise_sigma = 0.0;
  EXPECT_EQ(cv::norm(render_ir_frame(scene, 0, 3), render_ir_frame(scene, 9, 3), cv::NORM_INF),
            0.0);
}

TEST(SyntheticImaging, ExposureGainMultipliesAndSaturates) {
  VisibleScene scene = full_visible_scene();
  const cv::Mat normal = render_visible_frame(scene, 0, 5);
  // Share of the pixels with a channel at 255.
  const auto saturated_share = [](const cv::Mat& bgr) {
    cv::Mat brightest;
    cv::Mat channels[3];
    cv::split(bgr, channels);
    cv::max(channels[0], channels[1], brightest);
    cv::max(brightest, channels[2], brightest);
    return static_cast<double>(cv::countNonZero(brightest == 255)) /
           static_cast<double>(brightest.total());
  };
  EXPECT_LT(saturated_share(normal), 0.02);
  scene.imaging.exposure_gain = 2.8;
  const cv::Mat over = render_visible_frame(scene, 0, 5);
  EXPECT_GT(saturated_share(over), 0.5);  // over-exposure saturates large areas
  scene.imaging.exposure_gain = 0.5;
  const cv::Mat under = render_visible_frame(scene, 0, 5);
  EXPECT_NEAR(cv::mean(under)[0], 0.5 * cv::mean(normal)[0], 1.0);

  IrScene ir = flame_scene();
  ir.imaging.exposure_gain = 1.5;
  const cv::Mat hot = render_ir_frame(ir, 0, 5);
  const cv::Mat core = m::bright_mask(hot, 255.0);
  EXPECT_GT(cv::countNonZero(core), 500);  // the flame's core clips at 255
}

TEST(SyntheticImaging, MotionBlurSmearsHorizontallyOnly) {
  IrScene scene = flame_scene();
  const cv::Mat sharp = render_ir_frame(scene, 0, 5);
  scene.imaging.motion_blur_px = 15.0;
  const cv::Mat blurred = render_ir_frame(scene, 0, 5);
  const double threshold = 18.0 + 0.5 * (240.0 - 18.0);
  // Pixels on the flame's edges, between a quarter and three quarters of the
  // way from the background to the peak, along a row and along a column.
  const auto transition = [](const cv::Mat& line) {
    const double lo = 18.0 + 0.25 * (240.0 - 18.0);
    const double hi = 18.0 + 0.75 * (240.0 - 18.0);
    return cv::countNonZero((line > lo) & (line < hi));
  };
  const cv::Mat sharp_row = sharp.row(490);
  const cv::Mat blurred_row = blurred.row(490);
  EXPECT_LE(transition(sharp_row), 6);
  EXPECT_GE(transition(blurred_row), transition(sharp_row) + 8);  // the sides are smeared
  const cv::Mat sharp_column = sharp.col(640).rowRange(470, 520);
  const cv::Mat blurred_column = blurred.col(640).rowRange(470, 520);
  // The base edge, wider than the blur, is not.
  EXPECT_NEAR(transition(blurred_column), transition(sharp_column), 1.0);
  // Symmetric: the base stays centred.
  const cv::Mat half = m::bright_mask(blurred, threshold);
  const m::MaskExtent h = m::extent_of(half);
  EXPECT_NEAR(h.base_centre_x(half, 2), 640.0, 1.0);
  // Each row's profile is smoothed along the row only: the column sums are
  // unchanged away from the sides.
  cv::Mat sharp_rows;
  cv::Mat blurred_rows;
  cv::reduce(sharp, sharp_rows, 1, cv::REDUCE_SUM, CV_64F);
  cv::reduce(blurred, blurred_rows, 1, cv::REDUCE_SUM, CV_64F);
  EXPECT_LT(cv::norm(sharp_rows, blurred_rows, cv::NORM_INF),
            0.01 * cv::norm(sharp_rows, cv::NORM_INF));
}

// Render time is measured by firetrack-bench (BM_Render*), not by a timed test.

}  // namespace
