// The water jet in natural light (paper §4): a bright, slightly bluish-white
// stream from the nozzle along a gentle curve, thinning, breaking into
// droplets after breakup_fraction of its length, and a splash of spray and
// mist where it lands, through which the ground shows.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic::drawing {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// The jet's centreline: a quadratic Bezier whose mid-point is bowed by
// bend_px from the chord, toward +u (image right) for a positive bend, or
// toward +v for a horizontal chord.
struct Curve {
  cv::Point2d a, control, b;
  cv::Point2d at(double t) const {
    const double s = 1.0 - t;
    return s * s * a + 2.0 * s * t * control + t * t * b;
  }
  cv::Point2d normal(double t) const {
    const cv::Point2d d = 2.0 * (1.0 - t) * (control - a) + 2.0 * t * (b - control);
    const double n = std::hypot(d.x, d.y);
    return n > 1e-9 ? cv::Point2d(-d.y / n, d.x / n) : cv::Point2d(1.0, 0.0);
  }
};

Curve make_curve(const Jet& jet) {
  const cv::Point2d d = jet.landing_px - jet.nozzle_px;
  const double length = std::hypot(d.x, d.y);
  cv::Point2d n = length > 1e-9 ? cv::Point2d(-d.y / length, d.x / length) : cv::Point2d(1.0, 0.0);
  if (n.x < 0.0 || (n.x == 0.0 && n.y < 0.0)) {
    n = -n;
  }
  const cv::Point2d mid = 0.5 * (jet.nozzle_px + jet.landing_px);
  // The Bezier's mid-point is half way from the chord's to the control point.
  return {jet.nozzle_px, mid + 2.0 * jet.bend_px * n, jet.landing_px};
}

double width_at(const Jet& jet, double t) { return std::max(1.2, jet.width_px * (1.0 - 0.6 * t)); }

// The outline of the intact stream from t0 to t1 at `scale` times its width.
std::vector<cv::Point2d> stream_outline(const Curve& curve, const Jet& jet, double t0, double t1,
                                        double scale, int samples) {
  std::vector<cv::Point2d> left;
  std::vector<cv::Point2d> right;
  for (int i = 0; i <= samples; ++i) {
    const double t = t0 + (t1 - t0) * i / samples;
    const cv::Point2d p = curve.at(t);
    const cv::Point2d n = curve.normal(t) * (0.5 * scale * width_at(jet, t));
    left.push_back(p + n);
    right.push_back(p - n);
  }
  left.insert(left.end(), right.rbegin(), right.rend());
  return left;
}

void draw_splash(cv::Mat& frame, const Jet& jet, cv::RNG& rng) {
  const double r = std::max(jet.splash_radius_px, 2.0);
  const cv::Point2d c = jet.landing_px;
  const cv::Rect roi =
      clip_roi(frame.size(), cv::Rect2d(c.x - 1.6 * r, c.y - 1.6 * r, 3.2 * r, 3.2 * r));
  if (roi.empty()) {
    return;
  }
  // Mist: a patchy, translucent white-grey veil over the ground.
  Canvas mist(roi);
  mist.ellipse(c, {0.9 * r, 0.75 * r}, rng.uniform(-20.0, 20.0));
  cv::Mat veil = mist.field(0.3 * r);
  const cv::Mat patches = smooth_noise(roi.size(), std::max(2.0, r / 3.0), rng);
  veil = veil.mul(0.65 + 0.35 * patches);
  blend_colour(frame, roi, veil, {200.0F, 202.0F, 202.0F}, 0.7F);
  // Foam where the stream hits the ground.
  Canvas foam(roi);
  foam.ellipse(c, {0.3 * r, 0.22 * r}, 0.0);
  blend_colour(frame, roi, foam.field(0.12 * r + 0.5), {222.0F, 224.0F, 224.0F}, 0.4F);
  // Spray: droplets thrown all round, denser near the centre.
  Canvas spray(roi);
  const int count = std::min(900, static_cast<int>(5.0 * r) + 8);
  const double drop = std::clamp(r / 30.0, 0.6, 1.6);
  for (int i = 0; i < count; ++i) {
    const double angle = rng.uniform(0.0, kTwoPi);
    const double dist = r * std::pow(rng.uniform(0.0, 1.0), 0.7);
    const cv::Point2d p = c + cv::Point2d(dist * std::cos(angle), 0.8 * dist * std::sin(angle));
    // One draw per statement: the order of a call's arguments is unspecified,
    // and the same seed must give the same frame with every compiler.
    const double level = 255.0 * rng.uniform(0.25, 0.6);
    const double drop_radius = drop * rng.uniform(0.5, 1.3);
    spray.circle(p, drop_radius, cv::Scalar(level));
  }
  blend_colour(frame, roi, spray.field(0.0), {226.0F, 228.0F, 228.0F}, 1.0F);
}

}  // namespace

void draw_jet(cv::Mat& frame, const Jet& jet, int frame_index, std::uint64_t seed,
              std::vector<cv::Point2d>* centreline) {
  const Curve curve = make_curve(jet);
  const cv::Point2d d = jet.landing_px - jet.nozzle_px;
  const double length = std::hypot(d.x, d.y);
  const int samples = std::max(32, static_cast<int>(length / 2.0));
  if (centreline != nullptr) {
    centreline->clear();
    centreline->reserve(static_cast<std::size_t>(samples) + 1);
    for (int i = 0; i <= samples; ++i) {
      centreline->push_back(curve.at(static_cast<double>(i) / samples));
    }
  }
  cv::RNG rng = make_rng(seed, Stream::jet_frame, static_cast<std::uint64_t>(frame_index));
  const double breakup = std::clamp(jet.breakup_fraction, 0.0, 1.0);
  const double margin = 2.0 * jet.width_px + 4.0 * (1.0 - breakup) * jet.width_px + 4.0;
  double x0 = jet.nozzle_px.x;
  double x1 = x0;
  double y0 = jet.nozzle_px.y;
  double y1 = y0;
  for (int i = 1; i <= 32; ++i) {
    const cv::Point2d p = curve.at(i / 32.0);
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  const cv::Rect2d extent(x0 - margin, y0 - margin, x1 - x0 + 2.0 * margin, y1 - y0 + 2.0 * margin);
  const cv::Rect roi = clip_roi(frame.size(), extent);

  if (!roi.empty() && length > 1.0) {
    // Spray around the stream, and the stream itself up to breakup.
    Canvas sheath(roi);
    Canvas water(roi);
    Canvas droplets(roi);
    if (breakup > 0.0) {
      const int n = std::max(8, static_cast<int>(breakup * samples / 2));
      sheath.polygon(stream_outline(curve, jet, 0.0, breakup, 1.9, n));
      water.polygon(stream_outline(curve, jet, 0.0, breakup, 1.0, n));
      water.circle(curve.at(breakup), 0.45 * width_at(jet, breakup));
    }
    // Beyond breakup: ligaments, then droplets scattering more and more, with
    // the ground showing in the gaps.
    double t = breakup;
    while (t < 1.0 && length > 1.0) {
      const double frac = breakup < 1.0 ? (t - breakup) / (1.0 - breakup) : 1.0;
      const double w = width_at(jet, t);
      const cv::Point2d n = curve.normal(t);
      if (frac < 0.3) {
        const double piece = w * rng.uniform(1.5, 3.5) / length;
        const double t1 = std::min(1.0, t + piece);
        const double off = rng.gaussian(0.15 * w);
        water.line(curve.at(t) + n * off, curve.at(t1) + n * off, 0.85 * w,
                   cv::Scalar(255.0 * rng.uniform(0.85, 1.0)));
        t = t1 + w * rng.uniform(0.4, 1.2) * (1.0 + frac) / length;
      } else {
        const int drops = 1 + static_cast<int>(rng.uniform(0, 2));
        for (int k = 0; k < drops; ++k) {
          const cv::Point2d p = curve.at(t) + n * rng.gaussian(w * (0.3 + 2.0 * frac));
          const double level = 255.0 * rng.uniform(0.8, 1.0);  // one draw per statement
          droplets.circle(p, std::max(0.9, 0.5 * w * rng.uniform(0.6, 1.1)), cv::Scalar(level));
        }
        sheath.circle(curve.at(t), w * (0.9 + 1.2 * frac), cv::Scalar(200.0));
        t += w * rng.uniform(0.6, 1.6) * (1.0 + 0.5 * frac) / length;
      }
    }
    // Water is colour-consistent along the stream: bluish white at the
    // jet's brightness (its grey value, eq 10, is about `brightness`).
    const auto b = static_cast<float>(std::clamp(jet.brightness, 0.0, 255.0));
    const cv::Vec3f colour(std::min(255.0F, 1.06F * b), b, 0.94F * b);
    blend_colour(frame, roi, sheath.field(0.35 * jet.width_px + 0.5), colour, 0.25F);
    blend_colour(frame, roi, water.field(0.12 * jet.width_px + 0.3), colour, 0.97F);
    blend_colour(frame, roi, droplets.field(0.4), colour, 0.97F);
  }
  draw_splash(frame, jet, rng);
}

}  // namespace firetrack::synthetic::drawing
