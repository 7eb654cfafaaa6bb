// Far jets seen from behind their nozzle at the top edge: over the sky the
// jet is the sky's grey, over the ground a thin line that breaks into
// scattered droplets before its splash. Drawn here by the test itself (not
// by the project's renderers): a kind that firetrack-detect evaluate's far
// frames showed, where the trace from a seed on the ground swung off the
// droplets onto the ground beside them.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <random>

#include "firetrack/vision/landing_detector.hpp"

namespace firetrack::vision {
namespace {

struct FarJetFrame {
  cv::Mat frame;
  cv::Point2d nozzle_px;
  cv::Point2d landing_px;
};

// A 1280x720 frame: sky over the top 250 rows, textured ground below. The
// jet leaves the nozzle at (640, 0) in direction_deg and lands 560 px on;
// over the sky it does not show; over the ground it is a line 2 px wide to
// 72 % of its length, then droplets 2 to 6 px apart scattering up to
// scatter_px across (a spread growing toward the splash), then a splash of
// mist and droplets (none of the water where water is false). A stripe of paler ground (a path's
// edge, a kerb) 300 px long crosses the jet 20 px past its break-up at stripe_deg to it.
FarJetFrame draw_far_jet(std::uint64_t seed, double direction_deg, double stripe_deg,
                         double stripe_contrast_grey, double scatter_px, bool water = true) {
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const cv::Size size(1280, 720);
  constexpr int kSkyRows = 250;
  cv::theRNG().state = seed;
  cv::Mat texture(size, CV_32F);
  cv::randn(texture, 0.0, 1.0);
  cv::GaussianBlur(texture, texture, {0, 0}, 3.0);
  cv::normalize(texture, texture, -12.0, 12.0, cv::NORM_MINMAX);
  cv::Mat grey(size, CV_32F, cv::Scalar(170.0));
  cv::Mat ground = grey.rowRange(kSkyRows, size.height);
  ground = 100.0 + texture.rowRange(kSkyRows, size.height);

  const cv::Point2d nozzle(640.0, 0.0);
  const double angle = direction_deg * CV_PI / 180.0;
  const cv::Point2d along(std::cos(angle), std::sin(angle));
  const cv::Point2d across(-along.y, along.x);
  const double length_px = 560.0;
  const double breakup_px = 0.72 * length_px;
  const cv::Point2d landing = nozzle + length_px * along;
  // Drawn at a quarter pixel (shift 2), anti-aliased.
  const auto at = [](const cv::Point2d& p) {
    return cv::Point(cvRound(4 * p.x), cvRound(4 * p.y));
  };

  const cv::Point2d crossing = nozzle + (breakup_px + 20.0) * along;
  const double stripe_angle = (direction_deg + stripe_deg) * CV_PI / 180.0;
  const cv::Point2d stripe(std::cos(stripe_angle), std::sin(stripe_angle));
  cv::line(grey, crossing - 150.0 * stripe, crossing + 150.0 * stripe,
           cv::Scalar(100.0 + stripe_contrast_grey), 3, cv::LINE_AA);

  for (double s = 0.0; water && s < breakup_px; s += 0.5) {
    const cv::Point2d p = nozzle + s * along;
    if (p.y >= kSkyRows) cv::circle(grey, at(p), 4, cv::Scalar(185.0), -1, cv::LINE_AA, 2);
  }
  for (double s = breakup_px; water && s < length_px; s += 2.0 + 4.0 * uniform(rng)) {
    const double spread_px = scatter_px * (s - breakup_px) / (length_px - breakup_px);
    const cv::Point2d p = nozzle + s * along + spread_px * normal(rng) * across;
    cv::circle(grey, at(p), 5, cv::Scalar(195.0), -1, cv::LINE_AA, 2);
  }
  cv::Mat mist = cv::Mat::zeros(size, CV_32F);
  if (water) cv::circle(mist, landing, 12, cv::Scalar(40.0), -1, cv::LINE_AA);
  cv::GaussianBlur(mist, mist, {0, 0}, 4.0);
  grey += mist;
  for (int k = 0; water && k < 160; ++k) {
    const double r = 16.0 * std::sqrt(uniform(rng)) * (0.5 + 0.5 * uniform(rng));
    const double t = 2.0 * CV_PI * uniform(rng);
    cv::circle(grey, at(landing + r * cv::Point2d(std::cos(t), std::sin(t))), 5, cv::Scalar(200.0),
               -1, cv::LINE_AA, 2);
  }
  cv::Mat noise(size, CV_32F);
  cv::randn(noise, 0.0, 2.0);
  grey += noise;
  cv::Mat grey8;
  grey.convertTo(grey8, CV_8U);
  FarJetFrame out;
  cv::cvtColor(grey8, out.frame, cv::COLOR_GRAY2BGR);
  out.nozzle_px = nozzle;
  out.landing_px = landing;
  return out;
}

// Where the trace from a seed could turn with the chord over its last crest
// points, and move its crest 3 px across a step, it followed the stripe off
// the droplets (4 and 6 of the 10 found on the two stripes below, before). A far
// jet's image is nearly straight: the trace from a seed now turns slowly
// and searches its crest across the line it draws.
TEST(LandingFarJet, ThinJetBreakingUpOverAStripeOfGroundIsFoundAtItsSplash) {
  LandingPointDetector detector;
  JetDetection detection;
  for (const double stripe_deg : {20.0, 30.0}) {
    int found = 0;
    int frames = 0;
    for (const double direction_deg : {82.0, 86.0, 90.0, 94.0, 98.0}) {
      for (const double side : {-1.0, 1.0}) {
        const FarJetFrame far = draw_far_jet(40 + static_cast<std::uint64_t>(frames), direction_deg,
                                             side * stripe_deg, 35.0, 8.0);
        ++frames;
        detector.detect(far.frame, far.nozzle_px, detection);
        if (!detection.found) continue;
        ++found;
        EXPECT_LT(cv::norm(detection.landing_px - far.landing_px), 0.01 * far.frame.rows)
            << "direction " << direction_deg << " stripe " << side * stripe_deg;
      }
    }
    // Measured: 10 of 10 on each (4 and 6 of 10 before).
    EXPECT_EQ(frames, 10);
    EXPECT_GE(found, 9) << "stripe at " << stripe_deg << " deg";
  }
}

// The same frames without water: the stripe over the ground is a ridge that
// crosses the seeds' arcs, and ends in no splash. No jet.
TEST(LandingFarJet, TheStripeWithTheWaterOffIsNoJet) {
  LandingPointDetector detector;
  JetDetection detection;
  int frames = 0;
  for (const double stripe_deg : {20.0, 30.0}) {
    for (const double direction_deg : {82.0, 86.0, 90.0, 94.0, 98.0}) {
      for (const double side : {-1.0, 1.0}) {
        const FarJetFrame dry = draw_far_jet(40 + static_cast<std::uint64_t>(frames), direction_deg,
                                             side * stripe_deg, 35.0, 8.0, false);
        ++frames;
        detector.detect(dry.frame, dry.nozzle_px, detection);
        EXPECT_FALSE(detection.jet_found)
            << "direction " << direction_deg << " stripe " << side * stripe_deg << " status "
            << static_cast<int>(detection.status);
        EXPECT_FALSE(detection.found);
      }
    }
  }
  EXPECT_EQ(frames, 20);
}

}  // namespace
}  // namespace firetrack::vision
