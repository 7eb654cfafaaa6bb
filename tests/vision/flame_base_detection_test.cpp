// The flame's base, where it meets the ground, measured on a flame drawn
// through the IR bodies' rasteriser (the simulator's): its lowest extent
// to a fraction of a pixel and its width the burning area's, not the
// leaning flame's.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/synthetic/drawing.hpp"
#include "firetrack/vision/flame_detector.hpp"

namespace firetrack::vision {
namespace {

// A flame leaning across the view, drawn through the IR bodies' rasteriser
// as balls of flame: a bed of small balls in a row, their lowest edge at
// lowest_v_px (between two rows or not), under puffs that lean to the
// right. The base is where the bed meets the ground: its lowest extent to
// a fraction of a pixel, and its width the bed's, however far the flame
// leans.
TEST(FlameDetection, TheBaseIsTheBedsUnderAFlameLeaningAcrossTheView) {
  const cv::Size size(640, 480);
  constexpr double kBallRadiusPx = 2.0;
  constexpr double kBedHalfWidthPx = 6.0;  // the outer balls' outer edges
  for (const double lowest_v_px : {300.5, 300.2, 300.8}) {
    std::vector<synthetic::drawing::ImageDisc> balls;
    for (double u = 320.0 - kBedHalfWidthPx + kBallRadiusPx;
         u <= 320.0 + kBedHalfWidthPx - kBallRadiusPx + 1e-9; u += 1.0) {
      balls.push_back({{u, lowest_v_px - kBallRadiusPx}, kBallRadiusPx, 1.0});
    }
    for (int k = 0; k < 6; ++k) {
      balls.push_back({{324.0 + 3.0 * k, lowest_v_px - 10.0 - 4.0 * k}, 5.0 - 0.5 * k, 1.0});
    }
    const synthetic::drawing::IrBodyField field =
        synthetic::drawing::rasterise_ir_body(size, {}, 0.0, balls, 0.7);
    cv::Mat image(size, CV_8U);
    cv::randn(image, 18.0, 1.0);
    cv::Mat noise_free(field.intensity.size(), CV_8U);
    field.intensity.convertTo(noise_free, CV_8U, 180.0, 18.0);
    noise_free.copyTo(image(field.roi));
    FlameDetector detector;
    FlameDetection detection;
    detector.detect(image, detection);
    ASSERT_EQ(detection.candidates.size(), 1U) << lowest_v_px;
    const FlameCandidate& found = detection.candidates[0];
    EXPECT_NEAR(found.bottom_px.y, lowest_v_px, 0.2) << lowest_v_px;
    EXPECT_NEAR(found.bottom_px.x, 320.0, 0.3) << lowest_v_px;
    EXPECT_NEAR(found.base_width_px, 2.0 * kBedHalfWidthPx, 0.6) << lowest_v_px;
    EXPECT_GT(found.bbox_px.width, 3.0 * kBedHalfWidthPx) << "the flame does not lean";
    // The rows from the bottom up: the lowest first, each within the bed.
    ASSERT_GE(found.base_row_count, 3);
    EXPECT_LT(found.base_rows[1].v_px, found.base_rows[0].v_px);
    EXPECT_GE(found.base_rows[1].left_px, 320.0 - kBedHalfWidthPx - 0.5);
    EXPECT_LE(found.base_rows[1].right_px, 320.0 + kBedHalfWidthPx + 0.5);
  }
}

}  // namespace
}  // namespace firetrack::vision
