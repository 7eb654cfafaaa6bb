// A flame's shape in one frame: an irregular tongue, wide at a fixed base and
// narrowing to a tip that flickers (height, brightness, sway) from frame to
// frame, with a bright core and a soft glow. Shared by the IR and visible
// renderings, so a flame has the same shape with the filter in and out.

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"
#include "firetrack/synthetic/flame_physics.hpp"

namespace firetrack::synthetic::drawing {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int kOutlineSamples = 28;
constexpr double kBaseEdge = 0.0;  // the polygons' bottom edge below the base row, pixels

// A non-periodic signal of the frame index, about [-1, 1]: sines of
// incommensurate frequencies (radians per frame) plus per-frame jitter.
double flicker_signal(int frame, const std::array<double, 4>& phase, double jitter) {
  static constexpr std::array<double, 4> kFrequency{0.1732, 0.6180, 1.4142, 2.7183};
  static constexpr std::array<double, 4> kWeight{0.5, 1.0, 0.7, 0.5};
  double sum = 0.0;
  for (std::size_t i = 0; i < phase.size(); ++i) {
    sum += kWeight[i] * std::sin(kFrequency[i] * frame + phase[i]);
  }
  return std::clamp(0.75 * sum / 2.7 + 0.35 * jitter, -1.0, 1.0);
}

// A fire's pulsing at its puffing frequency (flame_physics.hpp): the
// fundamental strongest, then weaker terms at 2.3, 3.7 and 6.1 times it
// (the turbulence), and a little per-frame jitter.
double puffing_signal(double time_s, double frequency_hz, const std::array<double, 4>& phase,
                      double jitter) {
  static constexpr std::array<double, 4> kMultiple{1.0, 2.3, 3.7, 6.1};
  static constexpr std::array<double, 4> kWeight{1.0, 0.35, 0.2, 0.15};
  double sum = 0.0;
  for (std::size_t i = 0; i < phase.size(); ++i) {
    sum += kWeight[i] * std::sin(kTwoPi * kMultiple[i] * frequency_hz * time_s + phase[i]);
  }
  return std::clamp(sum / 1.7 + 0.1 * jitter, -1.0, 1.0);
}

// Ripples along one edge; zero at the base, so the base stays put.
struct EdgeWaves {
  std::array<double, 2> k{};      // radians per unit height
  std::array<double, 2> amp{};    // share of the half-width
  std::array<double, 2> phase{};  // this frame's
  double at(double t) const {
    return 1.0 +
           t * (amp[0] * std::sin(k[0] * t + phase[0]) + amp[1] * std::sin(k[1] * t + phase[1]));
  }
};

// Half-width profile of a tongue: the full half-width at the base, zero at the tip.
// It bulges a little above the base, then narrows, concave, to the tip.
double profile(double t) { return std::pow(1.0 - t, 1.25) * (1.0 + 1.6 * t); }

// The outline of a tongue with base centre `base` (image y of its bottom
// edge), height `height`, base width `width`, its centreline at height t
// offset by lean * t + sway * t^2.
std::vector<cv::Point2d> tongue(cv::Point2d base, double width, double height, double lean,
                                double sway, const EdgeWaves& left, const EdgeWaves& right) {
  std::vector<cv::Point2d> points;
  points.reserve(2 * kOutlineSamples + 2);
  for (int i = 0; i <= kOutlineSamples; ++i) {
    const double t = static_cast<double>(i) / kOutlineSamples;
    const double xc = base.x + lean * t + sway * t * t;
    const double half = 0.5 * width * profile(t) * left.at(t);
    points.emplace_back(xc - half, base.y - t * height);
  }
  for (int i = kOutlineSamples - 1; i >= 0; --i) {
    const double t = static_cast<double>(i) / kOutlineSamples;
    const double xc = base.x + lean * t + sway * t * t;
    const double half = 0.5 * width * profile(t) * right.at(t);
    points.emplace_back(xc + half, base.y - t * height);
  }
  return points;
}

}  // namespace

FlameFields render_flame(const Flame& flame, cv::Size image, std::size_t flame_index,
                         int frame_index, std::uint64_t seed) {
  FlameFields out;
  const double width = std::max(flame.width_px, 2.0);
  const double rest_height = std::max(flame.height_px, 2.0);
  const double flicker = std::clamp(flame.flicker, 0.0, 1.0);

  // The flame's own character, steady: phases, lean, edge ripples.
  cv::RNG own = make_rng(seed, Stream::flame_static, flame_index);
  std::array<std::array<double, 4>, 3> phases{};
  for (auto& signal : phases) {
    for (double& p : signal) {
      p = own.uniform(0.0, kTwoPi);
    }
  }
  // Its own slight lean, and the wind's (the centreline's offset at the tip).
  const double lean =
      own.gaussian(0.06) * width +
      std::tan(std::clamp(flame.lean_deg, -80.0, 80.0) * kTwoPi / 360.0) * rest_height;
  std::array<EdgeWaves, 2> edges{};
  std::array<double, 2> wave_speed{};
  for (std::size_t side = 0; side < 2; ++side) {
    edges[side].k = {own.uniform(5.0, 9.0), own.uniform(11.0, 17.0)};
    edges[side].amp = {own.uniform(0.07, 0.14), own.uniform(0.04, 0.08)};
    edges[side].phase = {own.uniform(0.0, kTwoPi), own.uniform(0.0, kTwoPi)};
    wave_speed[side] = own.uniform(0.8, 1.3);
  }

  // This frame: height, brightness and sway flicker; the ripples travel up.
  cv::RNG now =
      make_rng(seed, Stream::flame_frame, flame_index, static_cast<std::uint64_t>(frame_index));
  const bool physical = flame.diameter_m > 0.0 && flame.frame_rate_hz > 0.0;
  const double time_s = physical ? frame_index / flame.frame_rate_hz : 0.0;
  const double puffing_hz = physical ? puffing_frequency_hz(flame.diameter_m) : 0.0;
  auto signal = [&](const std::array<double, 4>& phase) {
    const double jitter = now.gaussian(1.0);
    return physical ? puffing_signal(time_s, puffing_hz, phase, jitter)
                    : flicker_signal(frame_index, phase, jitter);
  };
  const double s_height = signal(phases[0]);
  const double s_bright = signal(phases[1]);
  const double s_sway = signal(phases[2]);
  const double height = rest_height * (1.0 + 0.3 * flicker * s_height);
  out.height_px = height;
  out.brightness = 1.0 + 0.12 * flicker * s_bright;
  const double sway = 0.3 * width * flicker * s_sway;
  for (std::size_t side = 0; side < 2; ++side) {
    for (std::size_t w = 0; w < 2; ++w) {
      edges[side].amp[w] *= 1.0 + 1.5 * flicker;
      edges[side].phase[w] -=
          flicker * (wave_speed[side] * (w + 1) * frame_index + 0.6 * now.gaussian(1.0));
    }
  }

  // The polygons' bottom edge runs through the base row's pixel centres:
  // OpenCV's anti-aliasing spreads an edge over about a pixel, so the base
  // row ends up the lowest row above half the peak.
  const cv::Point2d base(flame.base_centre_px.x, flame.base_centre_px.y + kBaseEdge);
  const double glow_sigma = 0.2 * width + 2.0;
  const double margin = 3.0 * glow_sigma + 2.0;
  const double reach = 0.5 * width * 1.4 + std::abs(lean) + std::abs(sway) + 0.5 * width;
  out.roi = clip_roi(image, cv::Rect2d(base.x - reach - margin, base.y - height - margin,
                                       2.0 * (reach + margin), height + 2.0 * margin));
  if (out.roi.empty()) {
    return out;
  }

  Canvas body(out.roi);
  Canvas core(out.roi);
  body.polygon(tongue(base, width, height + kBaseEdge, lean, sway, edges[0], edges[1]));
  // The core: a smaller tongue inside the body, on the same base.
  const double core_height = 0.72 * (height + kBaseEdge);
  core.polygon(
      tongue(base, 0.55 * width, core_height, 0.72 * lean, 0.72 * 0.72 * sway, edges[0], edges[1]));
  // Side tongues, some frames: they leave the body low on one side and stay
  // below the main tip.
  const int tongues = flicker > 0.0 ? static_cast<int>(now.uniform(0.0, 1.0 + 1.6 * flicker)) : 0;
  for (int i = 0; i < tongues; ++i) {
    const double side = now.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
    const double t0 = now.uniform(0.12, 0.4);
    const double xc = base.x + lean * t0 + sway * t0 * t0;
    const cv::Point2d attach(xc + side * 0.3 * width * profile(t0), base.y - t0 * height);
    const double tongue_height = height * now.uniform(0.2, std::min(0.55, 0.92 - t0));
    const double tongue_sway = side * width * now.uniform(0.05, 0.3);
    body.polygon(tongue(attach, width * now.uniform(0.25, 0.4), tongue_height, 0.0, tongue_sway,
                        edges[1 - i % 2], edges[i % 2]));
  }

  cv::Mat body_field = body.field(std::max(0.6, 0.025 * width));
  out.core = core.field(std::max(2.0, 0.14 * width));
  cv::Mat glow = body_field.clone();
  soften(glow, glow_sigma);
  // Saturated where the core is, a little below it in the rest of the body,
  // about half at the body's edge, then the glow's tail.
  cv::Mat halo = 0.3 * out.core + 0.3 * glow;
  // The fuel bed hides the core's and the glow's blur below the base row, so
  // that the base is a sharp edge at any threshold.
  for (int y = 0; y < out.roi.height; ++y) {
    const double below = out.roi.y + y - flame.base_centre_px.y;
    if (below > 0.0) {
      const double hidden = std::exp(-2.0 * below * below);
      out.core.row(y) *= hidden;
      halo.row(y) *= hidden;
    }
  }
  out.intensity = 0.7 * body_field + halo;
  cv::min(out.intensity, 1.0, out.intensity);

  const cv::Mat bright = out.intensity >= 0.5;
  const cv::Rect box = cv::boundingRect(bright);
  out.bbox_px = box.empty() ? cv::Rect() : box + out.roi.tl();
  return out;
}

}  // namespace firetrack::synthetic::drawing
