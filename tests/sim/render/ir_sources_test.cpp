// The IR-filter frames' 3-D flames, embers and flickering distractors
// (src/sim/render/ir_sources.cpp), measured in the frames the renderer
// draws through the true camera: the lean follows the wind, the pulsing
// the fire's size, the brightness the range; embers are steady, exhausts
// as hot as their gas.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/synthetic/flame_physics.hpp"
#include "render_fixture.hpp"

namespace firetrack::sim {
namespace {

using test::camera_of;
using test::look_at;
using test::make_truth;

const cv::Size kSize(640, 360);
constexpr double kFrameRateHz = 25.0;

struct Measure {
  double radiant = 0.0;  // sum over the frame of what lies above the background
  double peak = 0.0;     // over the background
  cv::Point2d centroid;
};

Measure measure(const cv::Mat& frame, const cv::Mat& empty) {
  cv::Mat difference;
  cv::subtract(frame, empty, difference, cv::noArray(), CV_32F);
  cv::threshold(difference, difference, 6.0, 0.0, cv::THRESH_TOZERO);
  Measure m;
  const cv::Moments moments = cv::moments(difference);
  m.radiant = moments.m00;
  if (m.radiant > 0.0) m.centroid = {moments.m10 / m.radiant, moments.m01 / m.radiant};
  cv::minMaxLoc(difference, nullptr, &m.peak);
  return m;
}

class IrSources : public ::testing::Test {
 protected:
  IrSources()
      : truth_(make_truth(kSize)),
        camera_(camera_of(truth_)),
        settings_(quiet()),
        renderer_(settings_, {}) {}
  static RenderSettings quiet() {
    RenderSettings settings;
    settings.noise_sigma = 0.0;
    settings.frame_rate_hz = kFrameRateHz;
    return settings;
  }
  // Frames with and without the sources, the same ground: what they drew.
  Measure draw(const std::vector<RenderedFire>& fires, const geometry::JointAngles& joints,
               std::uint64_t frame_index, const std::vector<ScenarioDistractor>& distractors = {}) {
    if (distractors.empty()) {
      renderer_.render_ir({&camera_, joints}, fires, frame_index, frame_);
    } else {
      SceneRenderer with(settings_, distractors);
      with.render_ir({&camera_, joints}, fires, frame_index, frame_);
    }
    renderer_.render_ir({&camera_, joints}, {}, frame_index, empty_);
    return measure(frame_, empty_);
  }
  geometry::GroundLocaliser truth_;
  TrueCamera camera_;
  RenderSettings settings_;
  SceneRenderer renderer_;
  cv::Mat frame_;
  cv::Mat empty_;
};

RenderedFire fire_at(const Eigen::Vector2d& at, double diameter_m, double height_m) {
  RenderedFire fire;
  fire.ground_m = at;
  fire.diameter_m = diameter_m;
  fire.flame_height_m = height_m;
  fire.intensity = 1.0;
  return fire;
}

double dominant_frequency_hz(const std::vector<double>& series) {
  double mean = 0.0;
  for (double v : series) mean += v;
  mean /= static_cast<double>(series.size());
  double best_hz = 0.0;
  double best = -1.0;
  for (double hz = 0.3; hz <= 8.0; hz += 0.02) {
    double re = 0.0;
    double im = 0.0;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const double angle = 2.0 * std::numbers::pi * hz * static_cast<double>(k) / kFrameRateHz;
      re += (series[k] - mean) * std::cos(angle);
      im += (series[k] - mean) * std::sin(angle);
    }
    if (re * re + im * im > best) {
      best = re * re + im * im;
      best_hz = hz;
    }
  }
  return best_hz;
}

TEST_F(IrSources, TheFlameLeansWhereTheWindBlowsInTheImage) {
  const Eigen::Vector2d at(25.0, 25.0);
  const geometry::JointAngles joints = look_at(at);
  // The wind across the line of sight; its direction in the image from two
  // ground points' pixels.
  const Eigen::Vector2d across = Eigen::Vector2d(-at.y(), at.x()).normalized();
  const auto from = camera_.pixel_from_ground(at, joints);
  const auto to = camera_.pixel_from_ground(at + across, joints);
  ASSERT_TRUE(from && to);
  const Eigen::Vector2d image_wind = (*to - *from).normalized();
  RenderedFire calm = fire_at(at, 1.0, 2.0);
  RenderedFire windy = calm;
  windy.wind_mps = 4.0 * across;
  double shift_px = 0.0;
  for (std::uint64_t k = 0; k < 10; ++k) {
    const cv::Point2d upright = draw({calm}, joints, k).centroid;
    const cv::Point2d leaning = draw({windy}, joints, k).centroid;
    shift_px += image_wind.dot(Eigen::Vector2d(leaning.x - upright.x, leaning.y - upright.y));
  }
  // The 1 m fire leans about 66 degrees at 4 m/s: its centroid moves well
  // over a pixel downwind in the image at 35 m.
  EXPECT_GT(shift_px / 10.0, 3.0);
}

TEST_F(IrSources, ItsRadianceFlickersAtThePuffingFrequencyOfItsSize) {
  const Eigen::Vector2d at(20.0, 15.0);
  const geometry::JointAngles joints = look_at(at);
  for (const double diameter : {0.5, 2.0}) {
    std::vector<double> radiant;
    for (std::uint64_t k = 0; k < 250; ++k) {
      radiant.push_back(draw({fire_at(at, diameter, 1.5 * diameter)}, joints, k).radiant);
    }
    const double expected = synthetic::puffing_frequency_hz(diameter);
    EXPECT_NEAR(dominant_frequency_hz(radiant), expected, 0.15 * expected) << diameter;
  }
}

TEST_F(IrSources, ItDimsWithRangeAndASmallFarFireFillsItsPixelsInPart) {
  // A large fire near and far: no partial fill, so the peaks' ratio is the
  // band's transmittance between the ranges (within the flicker).
  const Eigen::Vector2d near(10.0, 8.0);
  const Eigen::Vector2d far(45.0, 40.0);
  double near_peak = 0.0;
  double far_peak = 0.0;
  double small_peak = 0.0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    near_peak += draw({fire_at(near, 3.0, 3.0)}, look_at(near), k).peak;
    far_peak += draw({fire_at(far, 3.0, 3.0)}, look_at(far), k).peak;
    small_peak += draw({fire_at(far, 0.1, 0.15)}, look_at(far), k).peak;
  }
  const double camera_to_near = std::hypot(near.norm(), test::kHeightM);
  const double camera_to_far = std::hypot(far.norm(), test::kHeightM);
  const double expected =
      synthetic::band_transmittance(camera_to_far) / synthetic::band_transmittance(camera_to_near);
  EXPECT_NEAR(far_peak / near_peak, expected, 0.08);
  // A 0.1 m fire at 66 m is about a pixel across: well below a large one's peak.
  EXPECT_LT(small_peak, 0.6 * far_peak);
  EXPECT_GT(small_peak, 0.0);
}

TEST_F(IrSources, EmbersGlowSteadilyWhereAFlameFlickers) {
  const Eigen::Vector2d at(20.0, 15.0);
  const geometry::JointAngles joints = look_at(at);
  RenderedFire embers;
  embers.ground_m = at;
  embers.intensity = 0.0;
  embers.diameter_m = 0.0;
  embers.burnt_diameter_m = 1.5;
  embers.residue_glow = 0.5;
  auto variation = [&](const RenderedFire& fire) {
    double sum = 0.0;
    double squares = 0.0;
    const int frames = 25;
    for (std::uint64_t k = 0; k < frames; ++k) {
      const double r = draw({fire}, joints, k).radiant;
      sum += r;
      squares += r * r;
    }
    const double mean = sum / frames;
    return std::sqrt(std::max(0.0, squares / frames - mean * mean)) / mean;
  };
  // Embers of 3 to 8 cm at 30 m fill their pixels in part: some of the
  // radiance they would give filling them, (240 - 18) * 0.5 * 0.75.
  const double embers_peak = draw({embers}, joints, 0).peak;
  EXPECT_GT(embers_peak, 0.2 * 83.0);
  EXPECT_LT(embers_peak, 83.0);
  EXPECT_LT(variation(embers), 0.005);
  EXPECT_GT(variation(fire_at(at, 1.5, 2.0)), 0.03);
  embers.residue_glow = 0.0;
  EXPECT_EQ(draw({embers}, joints, 0).radiant, 0.0);
}

TEST_F(IrSources, AnExhaustIsAsBrightAsItsGasIsHot) {
  const Eigen::Vector2d at(15.0, 10.0);
  const geometry::JointAngles joints = look_at(at);
  ScenarioDistractor exhaust;
  exhaust.kind = DistractorKind::exhaust;
  exhaust.x_m = at.x();
  exhaust.y_m = at.y();
  exhaust.size_m = 1.5;
  exhaust.temperature_c = 900.0;
  const double hot = draw({}, joints, 0, {exhaust}).peak;
  exhaust.temperature_c = 150.0;
  const double warm = draw({}, joints, 0, {exhaust}).peak;
  // The 8 cm pipe at 900 C, about 1.5 px across at 29 m, fills its pixels in
  // part; at 150 C it is lost in the ground's own texture.
  EXPECT_GT(hot, 20.0);
  EXPECT_LT(warm, 8.0);
  EXPECT_GT(hot, 4.0 * std::max(warm, 1.0));
}

}  // namespace
}  // namespace firetrack::sim
