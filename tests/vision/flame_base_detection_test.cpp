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

// A flame leaning across the view, drawn through the IR bodies' rasteriser:
// a bed (the burning area's outline, its lowest edge at v = 300.5, between
// two rows) under puffs that lean to the right. The base is where the bed
// meets the ground: its lowest extent to a fraction of a pixel, its width
// the bed's, however far the flame leans.
TEST(FlameDetection, TheBaseIsTheBedsUnderAFlameLeaningAcrossTheView) {
  const cv::Size size(640, 480);
  for (const double lowest_v_px : {300.5, 300.2, 300.8}) {
    constexpr double kBedHalfWidthPx = 6.0;
    const std::vector<cv::Point2d> bed{{320.0 - kBedHalfWidthPx, lowest_v_px - 4.0},
                                       {320.0 + kBedHalfWidthPx, lowest_v_px - 4.0},
                                       {320.0 + kBedHalfWidthPx, lowest_v_px},
                                       {320.0 - kBedHalfWidthPx, lowest_v_px}};
    std::vector<synthetic::drawing::ImageDisc> puffs;
    for (int k = 0; k < 6; ++k) {
      puffs.push_back({{324.0 + 3.0 * k, lowest_v_px - 8.0 - 4.0 * k}, 5.0 - 0.5 * k, 1.0});
    }
    const synthetic::drawing::IrBodyField field =
        synthetic::drawing::rasterise_ir_body(size, bed, 1.0, puffs, 0.7);
    cv::Mat image(size, CV_8U, cv::Scalar(18));
    cv::Mat roi = image(field.roi);
    field.intensity.convertTo(roi, CV_8U, 180.0, 18.0);
    FlameDetector detector;
    FlameDetection detection;
    detector.detect(image, detection);
    ASSERT_EQ(detection.candidates.size(), 1U) << lowest_v_px;
    const FlameCandidate& found = detection.candidates[0];
    EXPECT_NEAR(found.bottom_px.y, lowest_v_px, 0.2) << lowest_v_px;
    EXPECT_NEAR(found.bottom_px.x, 320.0, 0.3) << lowest_v_px;
    EXPECT_NEAR(found.base_width_px, 2.0 * kBedHalfWidthPx, 0.6) << lowest_v_px;
    EXPECT_GT(found.bbox_px.width, 3.0 * kBedHalfWidthPx) << "the flame does not lean";
    // The rows from the bottom up, each's edges about the bed's.
    ASSERT_GE(found.base_row_count, 3);
    EXPECT_NEAR(found.base_rows[1].left_px, 320.0 - kBedHalfWidthPx, 0.3);
    EXPECT_NEAR(found.base_rows[1].right_px, 320.0 + kBedHalfWidthPx, 0.3);
    EXPECT_LT(found.base_rows[1].v_px, found.base_rows[0].v_px);
  }
}

}  // namespace
}  // namespace firetrack::vision
