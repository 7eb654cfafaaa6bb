// Visible frames: a textured ground, the jet (bright, colour-consistent,
// thinning, breaking into droplets, ending in a splash), distractors that
// look like what they are, and orange flames.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "firetrack/synthetic/synthetic_frames.hpp"
#include "frame_measures.hpp"

namespace {

using firetrack::synthetic::DistractorKind;
using firetrack::synthetic::Flame;
using firetrack::synthetic::Jet;
using firetrack::synthetic::render_visible_frame;
using firetrack::synthetic::VisibleFrameTruth;
using firetrack::synthetic::VisibleScene;
namespace m = firetrack::synthetic::test;

VisibleScene jet_scene() {
  VisibleScene scene;
  scene.jet.nozzle_px = {620.0, 719.0};
  scene.jet.landing_px = {700.0, 260.0};
  scene.jet.bend_px = 20.0;
  scene.jet.width_px = 8.0;
  scene.jet.breakup_fraction = 0.7;
  scene.jet.splash_radius_px = 24.0;
  return scene;
}

// The unit normal of the centreline at sample i.
cv::Point2d normal_at(const std::vector<cv::Point2d>& line, std::size_t i) {
  const cv::Point2d d = line[std::min(i + 1, line.size() - 1)] - line[i == 0 ? 0 : i - 1];
  const double n = std::hypot(d.x, d.y);
  return {-d.y / n, d.x / n};
}

TEST(SyntheticVisibleFrame, HasTheSceneSizeAndIsBgr8Bit) {
  VisibleScene scene = jet_scene();
  scene.size = {800, 600};
  scene.jet.nozzle_px = {400.0, 599.0};
  scene.jet.landing_px = {420.0, 200.0};
  const cv::Mat frame = render_visible_frame(scene, 0, 1);
  EXPECT_EQ(frame.type(), CV_8UC3);
  EXPECT_EQ(frame.size(), cv::Size(800, 600));
}

TEST(SyntheticVisibleFrame, SameInputsGiveIdenticalBytesAndTheSeedChangesThem) {
  VisibleScene scene = jet_scene();
  scene.distractors = {{DistractorKind::white_shirt, {300.0, 300.0}, 120.0}};
  scene.imaging.noise_sigma = 4.0;
  const cv::Mat a = render_visible_frame(scene, 5, 100);
  EXPECT_EQ(cv::norm(a, render_visible_frame(scene, 5, 100), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, render_visible_frame(scene, 5, 101), cv::NORM_L1), 1000.0);
  // The spray moves from frame to frame, even without noise.
  scene.imaging.noise_sigma = 0.0;
  const cv::Mat f0 = render_visible_frame(scene, 0, 100);
  const cv::Mat f1 = render_visible_frame(scene, 1, 100);
  const cv::Rect splash(700 - 30, 260 - 30, 60, 60);
  EXPECT_GT(cv::norm(f0(splash), f1(splash), cv::NORM_L1), 500.0);
  // The ground does not.
  const cv::Rect ground(0, 0, 200, 200);
  EXPECT_EQ(cv::norm(f0(ground), f1(ground), cv::NORM_INF), 0.0);
}

TEST(SyntheticVisibleFrame, GroundIsTexturedAroundItsLevelWithSomeColour) {
  VisibleScene scene;
  scene.has_jet = false;
  scene.ground_level = 95.0;
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    const cv::Mat frame = render_visible_frame(scene, 0, seed);
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    cv::Scalar mean;
    cv::Scalar sigma;
    cv::meanStdDev(grey, mean, sigma);
    EXPECT_NEAR(mean[0], 95.0, 10.0) << seed;
    EXPECT_GT(sigma[0], 5.0) << seed;
    EXPECT_LT(sigma[0], 25.0) << seed;
    // Hardly any ground pixel is as bright as a jet.
    EXPECT_LT(cv::countNonZero(grey > 170), grey.total() / 1000) << seed;
    // Coloured: the channels differ.
    cv::Mat hsv;
    cv::cvtColor(frame, hsv, cv::COLOR_BGR2HSV);
    EXPECT_GT(cv::mean(hsv)[1], 20.0) << seed;
  }
}

TEST(SyntheticVisibleFrame, TruthCentrelineRunsFromNozzleToLandingBowedByTheBend) {
  const VisibleScene scene = jet_scene();
  VisibleFrameTruth truth;
  render_visible_frame(scene, 0, 1, &truth);
  EXPECT_TRUE(truth.has_jet);
  EXPECT_EQ(truth.landing_px, scene.jet.landing_px);
  ASSERT_GE(truth.jet_centreline_px.size(), 10U);
  EXPECT_NEAR(cv::norm(truth.jet_centreline_px.front() - scene.jet.nozzle_px), 0.0, 1e-9);
  EXPECT_NEAR(cv::norm(truth.jet_centreline_px.back() - scene.jet.landing_px), 0.0, 1e-9);
  // The middle sample is bend_px from the chord, toward +u.
  const cv::Point2d mid = truth.jet_centreline_px[truth.jet_centreline_px.size() / 2];
  const cv::Point2d chord = scene.jet.landing_px - scene.jet.nozzle_px;
  const cv::Point2d rel = mid - scene.jet.nozzle_px;
  const double signed_offset = (chord.x * rel.y - chord.y * rel.x) / cv::norm(chord);
  EXPECT_NEAR(std::abs(signed_offset), 20.0, 1.0);
  EXPECT_GT(mid.x, 0.5 * (scene.jet.nozzle_px.x + scene.jet.landing_px.x));
  // Samples are close together, nozzle first.
  for (std::size_t i = 1; i < truth.jet_centreline_px.size(); ++i) {
    EXPECT_LT(cv::norm(truth.jet_centreline_px[i] - truth.jet_centreline_px[i - 1]), 4.0);
  }
  VisibleScene dry = scene;
  dry.has_jet = false;
  VisibleFrameTruth none;
  render_visible_frame(dry, 0, 1, &none);
  EXPECT_FALSE(none.has_jet);
  EXPECT_TRUE(none.jet_centreline_px.empty());
}

TEST(SyntheticVisibleFrame, JetIsBrighterThanTheGroundAlongItsCentrelineBeforeBreakup) {
  const VisibleScene scene = jet_scene();
  VisibleFrameTruth truth;
  const cv::Mat frame = render_visible_frame(scene, 0, 3, &truth);
  const auto& line = truth.jet_centreline_px;
  const auto intact =
      static_cast<std::size_t>(0.95 * scene.jet.breakup_fraction * (line.size() - 1));
  int brighter = 0;
  int samples = 0;
  for (std::size_t i = 0; i < intact; ++i) {
    const double jet = m::grey_at(frame, line[i]);
    const cv::Point2d side = normal_at(line, i) * (3.0 * scene.jet.width_px);
    const double ground =
        std::max(m::grey_at(frame, line[i] + side), m::grey_at(frame, line[i] - side));
    EXPECT_GT(jet, 180.0) << i;
    brighter += jet > ground + 60.0 ? 1 : 0;
    ++samples;
  }
  EXPECT_GE(brighter, samples * 95 / 100);
}

TEST(SyntheticVisibleFrame, JetColourIsConsistentAlongItsLengthAndBluishWhite) {
  const VisibleScene scene = jet_scene();
  VisibleFrameTruth truth;
  const cv::Mat frame = render_visible_frame(scene, 0, 3, &truth);
  const auto& line = truth.jet_centreline_px;
  const auto intact =
      static_cast<std::size_t>(0.95 * scene.jet.breakup_fraction * (line.size() - 1));
  for (std::size_t i = 0; i + 3 < intact; ++i) {
    const cv::Vec3d a = m::pixel_at(frame, line[i]);
    const cv::Vec3d b = m::pixel_at(frame, line[i + 3]);
    // Eq 12's T1 stays far below a landing threshold along the jet.
    const double t1 = std::abs(m::grey_at(frame, line[i + 3]) - m::grey_at(frame, line[i])) +
                      m::colour_difference(a, b);
    EXPECT_LT(t1, 25.0) << i;
    EXPECT_GE(a[0], a[2]) << i;  // blue at least red
  }
  const cv::Vec3d start = m::pixel_at(frame, line[2]);
  EXPECT_NEAR(0.114 * start[0] + 0.587 * start[1] + 0.299 * start[2], scene.jet.brightness, 12.0);
}

TEST(SyntheticVisibleFrame, JetThinsTowardItsEnd) {
  const VisibleScene scene = jet_scene();
  VisibleFrameTruth truth;
  const cv::Mat frame = render_visible_frame(scene, 0, 3, &truth);
  const auto& line = truth.jet_centreline_px;
  const auto width_at = [&](std::size_t i) {
    int w = 0;
    const cv::Point2d n = normal_at(line, i);
    for (double s = -12.0; s <= 12.0; s += 0.5) {
      w += m::grey_at(frame, line[i] + n * s) > 160.0 ? 1 : 0;
    }
    return 0.5 * w;
  };
  const double near_nozzle = width_at(line.size() / 20);
  const double near_breakup = width_at(static_cast<std::size_t>(0.65 * (line.size() - 1)));
  EXPECT_NEAR(near_nozzle, scene.jet.width_px, 3.0);
  EXPECT_LT(near_breakup, 0.8 * near_nozzle);
  EXPECT_GT(near_breakup, 1.0);
}

TEST(SyntheticVisibleFrame, JetBreaksIntoSeparateDropletsAfterBreakup) {
  const VisibleScene scene = jet_scene();
  VisibleFrameTruth truth;
  const cv::Mat frame = render_visible_frame(scene, 0, 3, &truth);
  const auto& line = truth.jet_centreline_px;
  const std::size_t last = line.size() - 1;
  const auto broken_from = static_cast<std::size_t>(1.05 * scene.jet.breakup_fraction * last);
  // Beyond the splash's reach from the landing point.
  const double arc =
      cv::norm(scene.jet.landing_px - scene.jet.nozzle_px) / static_cast<double>(last);
  const std::size_t broken_to =
      last - static_cast<std::size_t>(1.2 * scene.jet.splash_radius_px / arc);
  ASSERT_LT(broken_from, broken_to);
  int gaps = 0;
  int water = 0;
  for (std::size_t i = broken_from; i < broken_to; ++i) {
    const double g = m::grey_at(frame, line[i]);
    gaps += g < scene.ground_level + 45.0 ? 1 : 0;
    water += g > 160.0 ? 1 : 0;
  }
  const auto n = static_cast<int>(broken_to - broken_from);
  EXPECT_GT(gaps, n / 10);   // the ground shows between droplets
  EXPECT_GT(water, n / 10);  // and there are droplets
  // Droplets scatter sideways: water beside the line, where the intact jet
  // has none.
  const auto beside = [&](std::size_t from, std::size_t to) {
    int count = 0;
    for (std::size_t i = from; i < to; ++i) {
      for (double s = 0.75; s <= 2.5; s += 0.25) {
        const cv::Point2d side = normal_at(line, i) * (s * scene.jet.width_px);
        count += m::grey_at(frame, line[i] + side) > scene.ground_level + 60.0 ? 1 : 0;
        count += m::grey_at(frame, line[i] - side) > scene.ground_level + 60.0 ? 1 : 0;
      }
    }
    return count;
  };
  const auto intact_from = static_cast<std::size_t>(0.4 * last);
  const auto intact_to = static_cast<std::size_t>(0.65 * last);
  EXPECT_EQ(beside(intact_from, intact_to), 0);
  EXPECT_GE(beside(broken_from, broken_to), 5);
}

TEST(SyntheticVisibleFrame, SplashDiffersInGreyAndColourFromTheJet) {
  const VisibleScene scene = jet_scene();
  for (int frame_index = 0; frame_index < 5; ++frame_index) {
    VisibleFrameTruth truth;
    const cv::Mat frame = render_visible_frame(scene, frame_index, 8, &truth);
    const auto& line = truth.jet_centreline_px;
    cv::Vec3d jet(0.0, 0.0, 0.0);
    for (std::size_t i = 0; i < 20; ++i) {
      jet += m::pixel_at(frame, line[i + line.size() / 4]);
    }
    jet *= 1.0 / 20.0;
    const double jet_grey = 0.114 * jet[0] + 0.587 * jet[1] + 0.299 * jet[2];
    const m::DiscMean splash =
        m::disc_mean(frame, scene.jet.landing_px, 0.7 * scene.jet.splash_radius_px);
    // Eq 12's T1 between the jet and the splash: a clear change.
    EXPECT_GT(std::abs(jet_grey - splash.grey) + m::colour_difference(jet, splash.bgr), 70.0);
    EXPECT_LT(splash.grey, jet_grey - 25.0);
    // The splash is there: brighter than the ground, and patchy.
    EXPECT_GT(splash.grey, scene.ground_level + 25.0);
    EXPECT_GT(splash.grey_sigma, 12.0);
  }
}

TEST(SyntheticVisibleFrame, SplashSpreadsRoundTheLandingPointToItsRadius) {
  const VisibleScene scene = jet_scene();
  const cv::Mat frame = render_visible_frame(scene, 0, 8);
  const double r = scene.jet.splash_radius_px;
  // Spray in every direction, out to about the radius, and not far beyond.
  for (const double angle : {0.0, 0.5 * CV_PI, CV_PI, 1.5 * CV_PI}) {
    const cv::Point2d dir(std::cos(angle), std::sin(angle));
    const m::DiscMean inner =
        m::disc_mean(frame, scene.jet.landing_px + dir * (0.55 * r), 0.25 * r);
    const m::DiscMean outside =
        m::disc_mean(frame, scene.jet.landing_px + dir * (1.7 * r), 0.25 * r);
    EXPECT_GT(inner.grey, outside.grey + 20.0) << angle;
  }
}

TEST(SyntheticVisibleFrame, DistractorsLookLikeWhatTheyAre) {
  const auto render = [](DistractorKind kind, double size) {
    VisibleScene scene;
    scene.has_jet = false;
    scene.distractors = {{kind, {640.0, 360.0}, size}};
    return render_visible_frame(scene, 0, 2);
  };
  {  // Sun glare: near white in the middle, soft at the edge.
    const cv::Mat f = render(DistractorKind::sun_glare, 200.0);
    const cv::Vec3d centre = m::pixel_at(f, {640.0, 360.0});
    EXPECT_GT(std::min({centre[0], centre[1], centre[2]}), 235.0);
    const double mid_edge = m::grey_at(f, {640.0, 360.0 + 0.3 * 200.0 * 0.9});
    EXPECT_GT(mid_edge, 120.0);
    EXPECT_LT(mid_edge, 235.0);
  }
  {  // A person: white torso, darker legs, a head.
    const cv::Mat f = render(DistractorKind::white_shirt, 200.0);
    const cv::Vec3d torso = m::pixel_at(f, {640.0, 360.0 - 0.1 * 200.0});
    EXPECT_GT(std::min({torso[0], torso[1], torso[2]}), 195.0);
    EXPECT_LT(std::max({torso[0], torso[1], torso[2]}) - std::min({torso[0], torso[1], torso[2]}),
              20.0);
    EXPECT_LT(m::grey_at(f, {640.0 - 0.07 * 200.0, 360.0 + 0.3 * 200.0}), 160.0);  // a leg
    EXPECT_LT(m::grey_at(f, {640.0, 360.0 - 0.41 * 200.0}), 190.0);                // the head
  }
  {  // A car: bright glints and dark windows.
    const cv::Mat f = render(DistractorKind::car, 300.0);
    cv::Mat grey;
    cv::cvtColor(f(cv::Rect(640 - 150, 360 - 70, 300, 140)), grey, cv::COLOR_BGR2GRAY);
    EXPECT_GT(cv::countNonZero(grey >= 250), 20);
    EXPECT_GT(cv::countNonZero(grey <= 70), 300);
  }
  {  // A puddle: darker than the ground, with specular highlights.
    VisibleScene scene;
    scene.has_jet = false;
    const cv::Mat ground = render_visible_frame(scene, 0, 2);
    const cv::Mat f = render(DistractorKind::puddle, 240.0);
    const cv::Rect body(640 - 100, 360 - 30, 200, 60);
    cv::Mat grey;
    cv::Mat ground_grey;
    cv::cvtColor(f(body), grey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(ground(body), ground_grey, cv::COLOR_BGR2GRAY);
    EXPECT_LT(cv::mean(grey)[0], cv::mean(ground_grey)[0]);
    EXPECT_GT(cv::countNonZero(grey >= 240), 10);
  }
  {  // A hot object is ordinary with the filter out: not bright.
    const cv::Mat f = render(DistractorKind::hot_object, 80.0);
    cv::Mat grey;
    cv::cvtColor(f(cv::Rect(640 - 40, 360 - 24, 80, 48)), grey, cv::COLOR_BGR2GRAY);
    double hi = 0.0;
    cv::minMaxLoc(grey, nullptr, &hi);
    EXPECT_LT(hi, 140.0);
  }
}

TEST(SyntheticVisibleFrame, FlamesAreBrightOrangeNotWaterColoured) {
  VisibleScene scene;
  scene.has_jet = false;
  Flame flame;
  flame.base_centre_px = {640.0, 500.0};
  flame.width_px = 60.0;
  flame.height_px = 80.0;
  scene.flames = {flame};
  const cv::Mat frame = render_visible_frame(scene, 0, 4);
  const cv::Vec3d body = m::pixel_at(frame, {640.0 - 20.0, 495.0});
  EXPECT_GT(body[2], body[1]);
  EXPECT_GT(body[1], body[0]);
  EXPECT_GT(body[2] - body[0], 80.0);
  const cv::Vec3d core = m::pixel_at(frame, {640.0, 480.0});
  EXPECT_GT(m::grey_at(frame, {640.0, 480.0}), 180.0);
  EXPECT_GT(core[2], core[0] + 40.0);  // unlike water, red well above blue
}

TEST(SyntheticVisibleFrame, ObjectsPartlyOrWhollyOutsideTheFrameAreClipped) {
  VisibleScene scene;
  scene.size = {64, 48};
  scene.jet.nozzle_px = {-40.0, 100.0};
  scene.jet.landing_px = {30.0, 20.0};
  scene.jet.splash_radius_px = 50.0;
  scene.distractors = {{DistractorKind::car, {60.0, 0.0}, 300.0},
                       {DistractorKind::puddle, {-500.0, -500.0}, 40.0}};
  Flame flame;
  flame.base_centre_px = {0.0, 47.0};
  flame.width_px = 200.0;
  flame.height_px = 300.0;
  scene.flames = {flame};
  scene.imaging = {5.0, 1.5, 30.0};
  VisibleFrameTruth truth;
  const cv::Mat frame = render_visible_frame(scene, 3, 1, &truth);
  EXPECT_EQ(frame.size(), cv::Size(64, 48));
  EXPECT_EQ(truth.landing_px, scene.jet.landing_px);
  // Degenerate jets and frames do not fail either.
  scene.jet.landing_px = scene.jet.nozzle_px;
  EXPECT_EQ(render_visible_frame(scene, 0, 1).size(), cv::Size(64, 48));
  scene.size = {0, 0};
  EXPECT_TRUE(render_visible_frame(scene, 0, 1, &truth).empty());
  EXPECT_FALSE(truth.has_jet);
}

}  // namespace
