// The fire's physics both renderers draw from (flame_physics.hpp): the
// puffing frequency, the tilt in the wind, the band's absorption and
// Planck's law, the 3-D puffs, and the rasteriser's true pixel coverage.

#include "firetrack/synthetic/flame_physics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/synthetic/drawing.hpp"
#include "firetrack/synthetic/synthetic_frames.hpp"

namespace firetrack::synthetic {
namespace {

constexpr double kFrameRateHz = 25.0;

// The frequency (Hz) of the largest DFT bin of a series sampled at
// kFrameRateHz, between low_hz and high_hz, its mean removed.
double dominant_frequency_hz(const std::vector<double>& series, double low_hz, double high_hz) {
  double mean = 0.0;
  for (double v : series) mean += v;
  mean /= static_cast<double>(series.size());
  const double n = static_cast<double>(series.size());
  double best_hz = 0.0;
  double best_power = -1.0;
  for (double hz = low_hz; hz <= high_hz; hz += 0.02) {
    double re = 0.0;
    double im = 0.0;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const double angle = 2.0 * std::numbers::pi * hz * static_cast<double>(k) / kFrameRateHz;
      re += (series[k] - mean) * std::cos(angle);
      im += (series[k] - mean) * std::sin(angle);
    }
    const double power = (re * re + im * im) / n;
    if (power > best_power) {
      best_power = power;
      best_hz = hz;
    }
  }
  return best_hz;
}

TEST(FlamePhysics, PuffingFrequencyIsOneAndAHalfOverTheRootOfTheDiameter) {
  EXPECT_NEAR(puffing_frequency_hz(1.0), 1.5, 1e-12);
  EXPECT_NEAR(puffing_frequency_hz(4.0), 0.75, 1e-12);
  EXPECT_NEAR(puffing_frequency_hz(0.25), 3.0, 1e-12);
}

TEST(FlamePhysics, FlamesStandUprightInCalmAndLeanMoreInStrongerWind) {
  EXPECT_EQ(flame_tilt_rad(0.0, 1.0), 0.0);
  // u_c for a 1 m fire is (9.81 * 0.04 * 1 / 1.2)^(1/3) = 0.689 m/s.
  EXPECT_EQ(flame_tilt_rad(0.6, 1.0), 0.0);
  EXPECT_NEAR(flame_tilt_rad(3.0, 1.0), std::acos(1.0 / std::sqrt(3.0 / 0.6890)), 2e-3);
  double previous = 0.0;
  for (double wind = 1.0; wind <= 10.0; wind += 1.0) {
    const double tilt = flame_tilt_rad(wind, 1.0);
    EXPECT_GT(tilt, previous) << wind;
    EXPECT_LT(tilt, 0.5 * std::numbers::pi);
    previous = tilt;
  }
  // A larger fire's own updraft resists the same wind better.
  EXPECT_LT(flame_tilt_rad(3.0, 4.0), flame_tilt_rad(3.0, 0.5));
}

TEST(FlamePhysics, TheBandsTransmittanceFallsWithRangeAndPlanckRanksTemperatures) {
  EXPECT_DOUBLE_EQ(band_transmittance(0.0), 1.0);
  EXPECT_NEAR(band_transmittance(65.0), std::exp(-0.65), 1e-12);
  EXPECT_LT(band_transmittance(60.0), band_transmittance(30.0));
  EXPECT_NEAR(band_radiance_share(kFlameTemperatureK), 1.0, 1e-12);
  EXPECT_LT(band_radiance_share(600.0), 0.1);
  EXPECT_LT(band_radiance_share(600.0), band_radiance_share(900.0));
  EXPECT_LT(band_radiance_share(900.0), band_radiance_share(1200.0));
}

TEST(FlamePhysics, TheShapesHeightPulsesAtThePuffingFrequency) {
  for (const double diameter : {0.3, 1.0, 3.0}) {
    FireBody fire;
    fire.diameter_m = diameter;
    fire.flame_height_m = 1.5 * diameter;
    std::vector<double> heights;
    for (int k = 0; k < 500; ++k) {
      heights.push_back(flame_shape_3d(fire, k / kFrameRateHz, 7, 0).height_m);
    }
    const double expected = puffing_frequency_hz(diameter);
    EXPECT_NEAR(dominant_frequency_hz(heights, 0.3, 8.0), expected, 0.1 * expected) << diameter;
  }
}

TEST(FlamePhysics, TheShapeLeansDownwindAndStandsOnItsBed) {
  FireBody calm;
  calm.diameter_m = 1.0;
  calm.flame_height_m = 2.0;
  FireBody windy = calm;
  windy.wind_mps = {4.0, 0.0};
  for (int k = 0; k < 25; ++k) {
    const FlameShape3d upright = flame_shape_3d(calm, 0.04 * k, 3, 1);
    const FlameShape3d leaning = flame_shape_3d(windy, 0.04 * k, 3, 1);
    ASSERT_FALSE(upright.puffs.empty());
    EXPECT_NEAR(upright.puffs.back().centre_m.x(), 0.0, 1e-9);
    // Downwind, by more than half the height at this tilt (about 66 degrees).
    EXPECT_GT(leaning.puffs.back().centre_m.x(), 0.5 * leaning.height_m);
    EXPECT_NEAR(leaning.puffs.back().centre_m.y(), 0.0, 1e-9);
    for (const FlamePuff& puff : leaning.puffs) {
      EXPECT_GE(puff.centre_m.z() - 0.8 * puff.radius_m, -1e-9);
    }
  }
}

TEST(IrBodies, ASmallBodyFillsItsPixelInPartAndKeepsItsRadiance) {
  const cv::Size image(64, 64);
  for (const double radius : {0.25, 0.6, 5.0}) {
    const drawing::IrBodyField field =
        drawing::rasterise_ir_body(image, {}, 0.0, {{cv::Point2d(31.3, 30.8), radius, 1.0}}, 0.0);
    double sum = 0.0;
    double peak = 0.0;
    cv::minMaxLoc(field.intensity, nullptr, &peak);
    sum = cv::sum(field.intensity)[0];
    const double area = std::numbers::pi * radius * radius;
    EXPECT_NEAR(sum, area, 0.12 * area + 0.02) << radius;
    if (radius < 0.5) {
      EXPECT_LT(peak, 0.35) << radius;
    }
    if (radius > 2.0) {
      EXPECT_NEAR(peak, 1.0, 1e-6) << radius;
    }
  }
}

// The camera model puts a pixel's centre on its integer index (cx is
// (width - 1) / 2 for the middle of the image): a body centred on a point
// is drawn about that point, not half a pixel up and to the left of it.
TEST(IrBodies, ABodyIsDrawnAboutItsCentreInTheCameraModelsPixels) {
  const cv::Size image(64, 64);
  for (const cv::Point2d centre : {cv::Point2d(31.0, 30.0), cv::Point2d(20.25, 40.6)}) {
    for (const double psf_sigma_px : {0.0, 0.7}) {
      const drawing::IrBodyField field =
          drawing::rasterise_ir_body(image, {}, 0.0, {{centre, 3.0, 1.0}}, psf_sigma_px);
      double sum = 0.0;
      cv::Point2d weighted(0.0, 0.0);
      for (int row = 0; row < field.intensity.rows; ++row) {
        for (int column = 0; column < field.intensity.cols; ++column) {
          const double value = field.intensity.at<float>(row, column);
          sum += value;
          weighted += value * cv::Point2d(field.roi.x + column, field.roi.y + row);
        }
      }
      ASSERT_GT(sum, 0.0);
      EXPECT_NEAR(weighted.x / sum, centre.x, 0.02) << psf_sigma_px;
      EXPECT_NEAR(weighted.y / sum, centre.y, 0.02) << psf_sigma_px;
    }
  }
}

TEST(GeneratorFlame, WithItsDiameterTheHeightPulsesAtThePuffingFrequency) {
  for (const double diameter : {0.25, 1.0}) {
    IrScene scene;
    scene.size = {320, 240};
    Flame flame;
    flame.base_centre_px = {160.0, 200.0};
    flame.width_px = 30.0;
    flame.height_px = 60.0;
    flame.flicker = 0.5;
    flame.diameter_m = diameter;
    flame.frame_rate_hz = kFrameRateHz;
    scene.flames = {flame};
    std::vector<double> heights;
    for (int k = 0; k < 250; ++k) {
      IrFrameTruth truth;
      render_ir_frame(scene, k, 5, &truth);
      heights.push_back(truth.flames[0].height_px);
    }
    const double expected = puffing_frequency_hz(diameter);
    EXPECT_NEAR(dominant_frequency_hz(heights, 0.3, 8.0), expected, 0.1 * expected) << diameter;
  }
}

TEST(GeneratorFlame, RangeDimsItAndWindLeansIt) {
  IrScene scene;
  scene.size = {320, 240};
  Flame flame;
  flame.base_centre_px = {160.0, 200.0};
  flame.width_px = 30.0;
  flame.height_px = 80.0;
  flame.flicker = 0.0;
  scene.flames = {flame};
  double near_peak = 0.0;
  double far_peak = 0.0;
  cv::minMaxLoc(render_ir_frame(scene, 0, 5), nullptr, &near_peak);
  scene.flames[0].range_m = 60.0;
  cv::minMaxLoc(render_ir_frame(scene, 0, 5), nullptr, &far_peak);
  EXPECT_NEAR((far_peak - 18.0) / (near_peak - 18.0), band_transmittance(60.0), 0.05);

  scene.flames[0].range_m = 0.0;
  scene.flames[0].lean_deg = 40.0;
  IrFrameTruth truth;
  render_ir_frame(scene, 0, 5, &truth);
  EXPECT_GT(truth.flames[0].bbox_px.x + 0.5 * truth.flames[0].bbox_px.width, 160.0 + 15.0);
}

}  // namespace
}  // namespace firetrack::synthetic
