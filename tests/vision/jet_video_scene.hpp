#pragma once
// Small jet videos for the video landing tests, drawn here and not by the
// project's renderers (src/synthetic, src/sim/render): textured ground, a
// translucent jet bowed about its chord that breaks into droplets before it
// lands, and a splash of scattered droplets stretched along the jet's
// direction with a faint mist. Its landing is the droplets' centre.

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace firetrack::test_scenes {

struct JetVideoFrame {
  bool water_on = true;
  cv::Point2d end_px;  // the landing, or a point beyond the frame's edge the jet runs to
  double bow_px = 25.0;
};

class JetVideoDrawer {
 public:
  JetVideoDrawer(cv::Size size, const cv::Point2d& nozzle_px, std::uint64_t seed)
      : size_(size), nozzle_px_(nozzle_px), random_(seed) {
    // Ground: coarse noise smoothed up to the frame, a grey-green lawn.
    cv::Mat coarse(size.height / 8 + 1, size.width / 8 + 1, CV_32FC1);
    random_.fill(coarse, cv::RNG::NORMAL, 0.0, 14.0);
    cv::Mat smooth;
    cv::resize(coarse, smooth, size, 0, 0, cv::INTER_CUBIC);
    cv::Mat fine(size, CV_32FC1);
    random_.fill(fine, cv::RNG::NORMAL, 0.0, 5.0);
    cv::Mat level = smooth + fine + 90.0;
    std::vector<cv::Mat> channels = {level * 0.8, level * 1.1, level * 0.9};
    cv::merge(channels, ground_);
  }

  // One frame; the jet and splash only with water_on.
  cv::Mat draw(const JetVideoFrame& spec) {
    cv::Mat frame = ground_.clone();
    if (spec.water_on) {
      cv::Mat mask(size_, CV_32FC1, cv::Scalar(0));
      draw_jet(spec, mask);
      cv::Mat mask3;
      cv::merge(std::vector<cv::Mat>{mask, mask, mask}, mask3);
      const cv::Mat water(size_, CV_32FC3, cv::Scalar(235, 232, 225));
      frame = frame.mul(cv::Scalar::all(1.0) - mask3) + water.mul(mask3);
    }
    cv::Mat noise(size_, CV_32FC3);
    random_.fill(noise, cv::RNG::NORMAL, 0.0, 3.0);
    frame += noise;
    cv::Mat out;
    frame.convertTo(out, CV_8UC3);
    return out;
  }

 private:
  cv::Point2d curve(const JetVideoFrame& spec, double t) const {
    const cv::Point2d chord = spec.end_px - nozzle_px_;
    const cv::Point2d normal = cv::Point2d(-chord.y, chord.x) / cv::norm(chord);
    const cv::Point2d control = 0.5 * (nozzle_px_ + spec.end_px) + 2.0 * spec.bow_px * normal;
    return (1 - t) * (1 - t) * nozzle_px_ + 2 * (1 - t) * t * control + t * t * spec.end_px;
  }

  void draw_jet(const JetVideoFrame& spec, cv::Mat& mask) {
    // The coherent part: a line 5 px wide at 0.6 opacity, to 80% of the way.
    std::vector<cv::Point> line;
    for (double t = 0.0; t <= 0.8; t += 0.01) line.push_back(curve(spec, t));
    cv::polylines(mask, line, false, cv::Scalar(0.6), 5, cv::LINE_AA);
    // Break-up: droplets along the rest, scattered across.
    for (int k = 0; k < 60; ++k) {
      const double t = random_.uniform(0.8, 1.0);
      const cv::Point2d p =
          curve(spec, t) + cv::Point2d(random_.gaussian(2.0), random_.gaussian(2.0));
      cv::circle(mask, p, 1 + random_.uniform(0, 2), cv::Scalar(0.7), cv::FILLED, cv::LINE_AA);
    }
    const bool lands_in_view = spec.end_px.x >= 0 && spec.end_px.y >= 0 &&
                               spec.end_px.x < size_.width && spec.end_px.y < size_.height;
    if (!lands_in_view) return;
    // The splash: droplets stretched along the jet's arrival, and a mist.
    const cv::Point2d along =
        (spec.end_px - curve(spec, 0.95)) / cv::norm(spec.end_px - curve(spec, 0.95));
    const cv::Point2d across{-along.y, along.x};
    for (int k = 0; k < 160; ++k) {
      const cv::Point2d p =
          spec.end_px + random_.gaussian(10.0) * along + random_.gaussian(6.0) * across;
      cv::circle(mask, p, 1 + random_.uniform(0, 2), cv::Scalar(0.8), cv::FILLED, cv::LINE_AA);
    }
    cv::Mat mist(size_, CV_32FC1, cv::Scalar(0));
    cv::circle(mist, spec.end_px, 14, cv::Scalar(0.25), cv::FILLED);
    cv::GaussianBlur(mist, mist, {0, 0}, 5.0);
    mask = cv::max(mask, mist);
  }

  cv::Size size_;
  cv::Point2d nozzle_px_;
  cv::RNG random_;
  cv::Mat ground_;
};

}  // namespace firetrack::test_scenes
