// The water-off reference the controller keeps (issue 18.1): the pose
// compensation by K R K^-1, the per-pixel median, the drops, and the
// landing found against a reference turned to the frame's view.

#include "firetrack/vision/water_off_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "firetrack/vision/landing_video.hpp"
#include "jet_video_scene.hpp"

namespace {

using namespace firetrack::vision;
using firetrack::test_scenes::JetVideoDrawer;

constexpr double kFocalPx = 500.0;
const cv::Size kSize{640, 360};
// The reference on with 5 frames (the default is off).
const firetrack::vision::WaterOffReferenceParams kReferenceOn = [] {
  firetrack::vision::WaterOffReferenceParams params;
  params.frames = 5;
  return params;
}();
const cv::Matx33d kCamera{kFocalPx, 0.0, 319.5, 0.0, kFocalPx, 179.5, 0.0, 0.0, 1.0};

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// A turn of the camera about its own axes: pan about y (x right, y down, z
// forward: a positive pan turns the view to the right), then tilt about x.
CameraRotation turned(double pan_deg, double tilt_deg) {
  const double p = radians(pan_deg);
  const double t = radians(tilt_deg);
  const cv::Matx33d pan{std::cos(p), 0.0,          std::sin(p), 0.0,        1.0,
                        0.0,         -std::sin(p), 0.0,         std::cos(p)};
  const cv::Matx33d tilt{1.0,          0.0, 0.0,         0.0,        std::cos(t),
                         -std::sin(t), 0.0, std::sin(t), std::cos(t)};
  return pan * tilt;
}

cv::Point2d apply(const cv::Matx33d& homography, const cv::Point2d& px) {
  const cv::Vec3d mapped = homography * cv::Vec3d(px.x, px.y, 1.0);
  return {mapped[0] / mapped[2], mapped[1] / mapped[2]};
}

cv::Mat textured(std::uint64_t seed) {
  cv::RNG random(seed);
  cv::Mat coarse(kSize.height / 8, kSize.width / 8, CV_8UC1);
  random.fill(coarse, cv::RNG::UNIFORM, 40, 200);
  cv::Mat image;
  cv::resize(coarse, image, kSize, 0, 0, cv::INTER_CUBIC);
  return image;
}

TEST(RotationHomography, APanMovesTheCentreByTheFocalLengthTimesTheTangent) {
  // The direction on the optical axis, after the camera pans right by 4
  // deg, is seen 500 tan(4 deg) = 34.96 px left of the centre, on its row.
  const cv::Point2d centre{319.5, 179.5};
  const cv::Point2d seen = apply(rotation_homography(kCamera, turned(0, 0), turned(4, 0)), centre);
  EXPECT_NEAR(seen.x, 319.5 - kFocalPx * std::tan(radians(4.0)), 1.0);
  EXPECT_NEAR(seen.y, 179.5, 1.0);
}

TEST(RotationHomography, AGeneralTurnMapsAPointWhereOpenCvProjectsItsDirection) {
  const CameraRotation from = turned(10.0, -30.0);
  const CameraRotation to = turned(12.5, -28.0);
  const cv::Point2d pixel{520.0, 60.0};
  // The pixel's direction in the ground frame, projected by OpenCV into
  // the second camera (its rotation from ground to camera, no translation).
  const cv::Vec3d ray = kCamera.inv() * cv::Vec3d(pixel.x, pixel.y, 1.0);
  const cv::Vec3d ground = from * ray;
  cv::Mat rvec;
  cv::Rodrigues(cv::Mat(to.t()), rvec);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(std::vector<cv::Point3d>{{ground[0], ground[1], ground[2]}}, rvec,
                    cv::Mat::zeros(3, 1, CV_64F), cv::Mat(kCamera), cv::Mat(), projected);
  const cv::Point2d mapped = apply(rotation_homography(kCamera, from, to), pixel);
  EXPECT_LT(cv::norm(mapped - projected.front()), 1.0);
  EXPECT_NEAR(turn_between_deg(from, to), 3.2, 0.1);  // about sqrt(2.5^2 + 2^2)
}

TEST(WaterOffReference, AKnownTurnPutsAKnownPointOfTheReferenceWithinAPixel) {
  WaterOffReference reference(kReferenceOn, kCamera, kSize);
  cv::Mat frame(kSize, CV_8UC1, cv::Scalar(60));
  const cv::Point2d dot{400.0, 120.0};
  cv::circle(frame, cv::Point(400, 120), 3, cv::Scalar(250), cv::FILLED);
  for (int k = 0; k < 5; ++k) reference.offer(frame, turned(0, 0));
  ASSERT_TRUE(reference.freeze());
  // Pan left 2 deg, tilt up 1.5 deg: the dot moves right and down.
  const CameraRotation now = turned(-2.0, 1.5);
  const cv::Mat* uncovered = nullptr;
  const cv::Mat* view = reference.view_at(now, &uncovered);
  ASSERT_NE(view, nullptr);
  cv::Moments moments = cv::moments(*view > 150, true);
  ASSERT_GT(moments.m00, 0.0);
  const cv::Point2d found{moments.m10 / moments.m00, moments.m01 / moments.m00};
  // Independently: the dot's direction, in the turned camera.
  const cv::Vec3d ray = now.t() * (kCamera.inv() * cv::Vec3d(dot.x, dot.y, 1.0));
  const cv::Point2d expected{kFocalPx * ray[0] / ray[2] + 319.5,
                             kFocalPx * ray[1] / ray[2] + 179.5};
  EXPECT_GT(expected.x - dot.x, 15.0);  // the turn moved it
  EXPECT_LT(cv::norm(found - expected), 1.0) << found << " against " << expected;
  // The strip the turn brought into view is uncovered; the middle is not.
  EXPECT_EQ(uncovered->at<uchar>(180, 2), 255);
  EXPECT_EQ(uncovered->at<uchar>(180, 320), 0);
}

TEST(WaterOffReference, TheMedianLeavesOutWhatCrossedOneFrame) {
  WaterOffReference reference(kReferenceOn, kCamera, kSize);
  const cv::Mat ground = textured(3);
  for (int k = 0; k < 5; ++k) {
    cv::Mat frame = ground.clone();
    if (k == 2) cv::circle(frame, {200, 200}, 10, cv::Scalar(255), cv::FILLED);  // a bird
    cv::Mat colour;
    cv::cvtColor(frame, colour, cv::COLOR_GRAY2BGR);
    reference.offer(colour, turned(0, 0));
  }
  EXPECT_EQ(reference.still_frames(), 5);
  ASSERT_TRUE(reference.freeze());
  EXPECT_EQ(reference.state(), ReferenceState::valid);
  EXPECT_EQ(reference.kept_frames(), 0);
  EXPECT_LE(cv::norm(reference.reference(), ground, cv::NORM_INF), 1.0);
}

TEST(WaterOffReference, FramesAtAnotherOrientationAreTurnedIntoTheNewestView) {
  WaterOffReference reference(kReferenceOn, kCamera, kSize);
  const cv::Mat ground = textured(5);
  const CameraRotation older = turned(1.0, 0.0);
  const CameraRotation newest = turned(0.0, 0.0);
  // The older frames see the ground as turned by 1 deg.
  cv::Mat older_view;
  cv::warpPerspective(ground, older_view, rotation_homography(kCamera, newest, older), kSize,
                      cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  for (int k = 0; k < 3; ++k) reference.offer(older_view, older);
  for (int k = 0; k < 2; ++k) reference.offer(ground, newest);
  EXPECT_EQ(reference.still_frames(), 2);
  ASSERT_TRUE(reference.freeze());
  // The median is of the three turned older frames: the ground, within
  // the resampling's error, away from the edges.
  cv::Mat difference;
  cv::absdiff(reference.reference(), ground, difference);
  const cv::Rect inner(40, 20, kSize.width - 80, kSize.height - 40);
  EXPECT_LT(cv::mean(difference(inner))[0], 2.0);
}

TEST(WaterOffReference, AViewTurnedTooFarDropsTheReferenceAndSaysWhy) {
  WaterOffReference reference(kReferenceOn, kCamera, kSize);
  for (int k = 0; k < 5; ++k) reference.offer(textured(7), turned(0, 0));
  ASSERT_TRUE(reference.freeze());
  const cv::Mat* uncovered = nullptr;
  EXPECT_NE(reference.view_at(turned(3.0, 0.0), &uncovered), nullptr);
  EXPECT_EQ(reference.view_at(turned(7.0, 0.0), &uncovered), nullptr);
  EXPECT_EQ(reference.state(), ReferenceState::dropped);
  EXPECT_NE(reference.note().find("turned 7.00 deg"), std::string::npos) << reference.note();
  // Dropped stays dropped, even back at the reference's own view.
  EXPECT_EQ(reference.view_at(turned(0.0, 0.0), &uncovered), nullptr);
}

TEST(WaterOffReference, ATurnLeavingTooLittleOfTheReferenceInViewDropsIt) {
  WaterOffReferenceParams params = kReferenceOn;
  params.max_turn_deg = 45.0;
  WaterOffReference reference(params, kCamera, kSize);
  for (int k = 0; k < 5; ++k) reference.offer(textured(9), turned(0, 0));
  ASSERT_TRUE(reference.freeze());
  const cv::Mat* uncovered = nullptr;
  // 30 deg of pan in a 65 deg wide view leaves less than 0.6 of it.
  EXPECT_EQ(reference.view_at(turned(30.0, 0.0), &uncovered), nullptr);
  EXPECT_NE(reference.note().find("covers"), std::string::npos) << reference.note();
}

TEST(WaterOffReference, NoFrameKeptIsNoReferenceAndBadFramesAreRefused) {
  WaterOffReference reference(kReferenceOn, kCamera, kSize);
  EXPECT_FALSE(reference.freeze());
  EXPECT_EQ(reference.state(), ReferenceState::none);
  EXPECT_NE(reference.note().find("no water-off frame"), std::string::npos);
  EXPECT_THROW(reference.offer(cv::Mat(100, 100, CV_8UC1), turned(0, 0)), std::invalid_argument);
  EXPECT_THROW(reference.offer(cv::Mat(kSize, CV_16UC1), turned(0, 0)), std::invalid_argument);
  WaterOffReferenceParams off;
  off.frames = 0;
  WaterOffReference none(off, kCamera, kSize);
  none.offer(textured(1), turned(0, 0));
  EXPECT_FALSE(none.freeze());
}

// The jet and its landing seen after the camera panned 2 deg since the
// water-off frames: against the reference turned to the view, the landing
// is found where the turn put it; against the unturned one the ground's
// texture is change everywhere.
TEST(WaterOffReference, TheLandingIsFoundInATurnedViewAgainstTheTurnedReference) {
  const cv::Point2d nozzle_at_reference{300.0, 359.0};
  const cv::Point2d landing_at_reference{360.0, 120.0};
  JetVideoDrawer drawer(kSize, nozzle_at_reference, 11);
  WaterOffReference reference(kReferenceOn, kCamera, kSize);
  const CameraRotation before = turned(0.0, 0.0);
  for (int k = 0; k < 5; ++k) reference.offer(drawer.draw({false, {}, 0.0}), before);
  ASSERT_TRUE(reference.freeze());
  const CameraRotation now = turned(-2.0, 0.0);
  const cv::Matx33d turn = rotation_homography(kCamera, before, now);
  const cv::Point2d landing_now = apply(turn, landing_at_reference);
  const cv::Point2d nozzle_now = apply(turn, nozzle_at_reference);
  VideoLandingParams params;
  params.require_splash = true;
  VideoLandingDetector compensated(params, {0, 0});
  VideoLandingDetector uncompensated(params, {0, 0});
  VideoLanding landing;
  VideoLanding landing_unturned;
  int found = 0;
  int found_unturned_near = 0;
  for (int k = 0; k < 9; ++k) {
    cv::Mat frame;
    cv::warpPerspective(drawer.draw({true, landing_at_reference, 25.0}), frame, turn, kSize,
                        cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    const cv::Mat* uncovered = nullptr;
    const cv::Mat* view = reference.view_at(now, &uncovered);
    ASSERT_NE(view, nullptr);
    compensated.process_against(frame, *view, *uncovered, nozzle_now, landing);
    if (landing.landing_in_view && cv::norm(landing.landing_px - landing_now) <= 3.6) ++found;
    uncompensated.process_against(frame, reference.reference(), cv::Mat(), nozzle_now,
                                  landing_unturned);
    if (landing_unturned.landing_in_view &&
        cv::norm(landing_unturned.landing_px - landing_now) <= 3.6) {
      ++found_unturned_near;
    }
  }
  EXPECT_GE(found, 8);
  ASSERT_TRUE(landing.window_found);
  EXPECT_LT(cv::norm(landing.window_landing_px - landing_now), 3.6);
  EXPECT_LT(landing.window_spread_px, 3.0);
  EXPECT_LT(found_unturned_near, found);
}

}  // namespace

// After a turn only the region to be judged is resampled (the controller's
// search region about the water): there the turned view is the one the
// whole frame's resampling gives, pixel for pixel; outside it every pixel
// is uncovered (no change), and a later region beyond the first at the
// same orientation is resampled in turn.
TEST(WaterOffReference, ATurnedViewIsResampledOnlyWithinTheRegionJudged) {
  WaterOffReference whole(kReferenceOn, kCamera, kSize);
  WaterOffReference part(kReferenceOn, kCamera, kSize);
  const cv::Mat ground = textured(13);
  for (int k = 0; k < 5; ++k) {
    whole.offer(ground, turned(0, 0));
    part.offer(ground, turned(0, 0));
  }
  ASSERT_TRUE(whole.freeze());
  ASSERT_TRUE(part.freeze());
  const CameraRotation now = turned(1.5, -1.0);
  const cv::Mat* whole_uncovered = nullptr;
  const cv::Mat* whole_view = whole.view_at(now, &whole_uncovered);
  ASSERT_NE(whole_view, nullptr);
  const cv::Rect region(200, 100, 180, 220);
  const cv::Mat* part_uncovered = nullptr;
  const cv::Mat* part_view = part.view_at(now, &part_uncovered, region);
  ASSERT_NE(part_view, nullptr);
  EXPECT_EQ(cv::norm((*part_view)(region), (*whole_view)(region), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm((*part_uncovered)(region), (*whole_uncovered)(region), cv::NORM_INF), 0.0);
  cv::Mat outside = part_uncovered->clone();
  outside(region).setTo(255);
  EXPECT_EQ(cv::countNonZero(outside), kSize.area());
  EXPECT_EQ(part_uncovered->at<uchar>(180, 320), 0);  // inside the region, seen
  EXPECT_EQ(part_uncovered->at<uchar>(50, 50), 255);  // outside it
  // Another region at the same orientation: resampled there too.
  const cv::Rect other(20, 20, 100, 100);
  part_view = part.view_at(now, &part_uncovered, other);
  ASSERT_NE(part_view, nullptr);
  EXPECT_EQ(cv::norm((*part_view)(other), (*whole_view)(other), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm((*part_uncovered)(other), (*whole_uncovered)(other), cv::NORM_INF), 0.0);
}

TEST(LandingSearchRegion, BoxesTheNozzleAndTheExpectedLandingsWithAMarginWithinTheFrame) {
  // Margin 0.25 of 360 rows: 90 px each side.
  const cv::Rect region = landing_search_region(kSize, {300.0, 359.0}, {{340.0, 120.0}});
  EXPECT_EQ(region.x, 210);
  EXPECT_EQ(region.y, 30);
  EXPECT_EQ(region.x + region.width, 431);
  EXPECT_EQ(region.y + region.height, 360);  // the frame's bottom
  // A nozzle below the frame counts at the frame's edge; nothing expected
  // is the whole frame.
  const cv::Rect clipped = landing_search_region(kSize, {300.0, 900.0}, {{300.0, 200.0}});
  EXPECT_EQ(clipped.y + clipped.height, 360);
  EXPECT_EQ(landing_search_region(kSize, {300.0, 359.0}, {}), cv::Rect(0, 0, 640, 360));
}
