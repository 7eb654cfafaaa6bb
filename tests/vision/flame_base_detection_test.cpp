// The flame's base, where it meets the ground, measured on a flame drawn
// through the IR bodies' rasteriser (the simulator's): its lowest extent
// to a fraction of a pixel and its width the burning area's, not the
// leaning flame's.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "firetrack/synthetic/drawing.hpp"
#include "firetrack/vision/flame_detector.hpp"

namespace firetrack::vision {
namespace {

// The IR frame of a bed and flame drawn as balls (whose coverage the
// rasteriser draws exactly): on a dark background with sensor noise.
cv::Mat ir_frame_of(cv::Size size, const std::vector<synthetic::drawing::ImageDisc>& balls) {
  const synthetic::drawing::IrBodyField field =
      synthetic::drawing::rasterise_ir_body(size, {}, 0.0, balls, 0.7);
  cv::Mat image(size, CV_8U);
  cv::randn(image, 18.0, 1.0);
  cv::Mat noise_free(field.intensity.size(), CV_8U);
  field.intensity.convertTo(noise_free, CV_8U, 180.0, 18.0);
  noise_free.copyTo(image(field.roi));
  return image;
}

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
    const cv::Mat image = ir_frame_of(size, balls);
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
    EXPECT_LT(found.base_rows[1].left_px.y, found.base_rows[0].left_px.y);
    EXPECT_GE(found.base_rows[1].left_px.x, 320.0 - kBedHalfWidthPx - 0.5);
    EXPECT_LE(found.base_rows[1].right_px.x, 320.0 + kBedHalfWidthPx + 0.5);
  }
}

// Toward a point: the image's down looking straight down at the ground,
// where every vertical line runs toward the image of the point below the
// camera.
class TowardNadir final : public ImageDown {
 public:
  explicit TowardNadir(cv::Point2d nadir_px) : nadir_px_(nadir_px) {}
  std::optional<cv::Point2d> at(const cv::Point2d& pixel_px) const override {
    return nadir_px_ - pixel_px;
  }

 private:
  cv::Point2d nadir_px_;
};

// Looking straight down, a flame stands out radially from the nadir's image
// point: here the nadir lies far to the left, the bed is a disc and the
// flame's puffs run right, away from it. The base is the bed's end nearest
// the nadir and its width the bed's across that way; the image's lowest
// row is only the bed's side.
TEST(FlameDetection, LookingDownTheBaseIsTheBlobsEndTowardTheNadir) {
  const cv::Size size(640, 480);
  const cv::Point2d bed_centre_px(320.0, 240.0);
  constexpr double kBedRadiusPx = 6.0;
  constexpr double kBallRadiusPx = 2.0;
  std::vector<synthetic::drawing::ImageDisc> balls;
  for (double du = -kBedRadiusPx + kBallRadiusPx; du <= kBedRadiusPx - kBallRadiusPx + 1e-9;
       du += 1.0) {
    for (double dv = -kBedRadiusPx + kBallRadiusPx; dv <= kBedRadiusPx - kBallRadiusPx + 1e-9;
         dv += 1.0) {
      if (std::hypot(du, dv) > kBedRadiusPx - kBallRadiusPx + 1e-9) continue;
      balls.push_back({bed_centre_px + cv::Point2d(du, dv), kBallRadiusPx, 1.0});
    }
  }
  for (int k = 0; k < 6; ++k) {
    balls.push_back({{bed_centre_px.x + 8.0 + 4.0 * k, bed_centre_px.y}, 5.0 - 0.5 * k, 1.0});
  }
  const cv::Mat image = ir_frame_of(size, balls);

  FlameDetector detector;
  FlameDetection detection;
  const TowardNadir down({-2000.0, 240.0});
  detector.detect(image, detection, &down);
  ASSERT_EQ(detection.candidates.size(), 1U);
  const FlameCandidate& found = detection.candidates[0];
  EXPECT_NEAR(found.bottom_px.x, bed_centre_px.x - kBedRadiusPx, 0.3);
  EXPECT_NEAR(found.bottom_px.y, bed_centre_px.y, 0.5);
  double widest_row_px = 0.0;
  for (int k = 0; k < found.base_row_count; ++k) {
    const FlameCandidate::Row& row = found.base_rows[static_cast<std::size_t>(k)];
    widest_row_px = std::max(widest_row_px, cv::norm(row.right_px - row.left_px));
  }
  EXPECT_NEAR(widest_row_px, 2.0 * kBedRadiusPx, 0.6) << "the bed's diameter across the way down";
  // The rows run across the way down: each a column here, the nearest
  // the nadir first, its left edge the one nearer the image's top.
  ASSERT_GE(found.base_row_count, 3);
  EXPECT_GT(found.base_rows[1].left_px.x, found.base_rows[0].left_px.x);
  EXPECT_NEAR(found.base_rows[1].left_px.x, found.base_rows[1].right_px.x, 1e-9);
  EXPECT_LT(found.base_rows[1].left_px.y, found.base_rows[1].right_px.y);

  // Measured along the image's columns instead, the base is the bed's side.
  detector.detect(image, detection);
  ASSERT_EQ(detection.candidates.size(), 1U);
  EXPECT_GT(detection.candidates[0].bottom_px.y, bed_centre_px.y + kBedRadiusPx - 1.0);
}

}  // namespace
}  // namespace firetrack::vision
