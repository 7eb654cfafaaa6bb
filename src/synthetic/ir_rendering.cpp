// The IR-filter (4.2-4.5 um) frame: a dim, low-contrast background; the
// daylight distractors the filter strips down to faint shapes; hot objects,
// bright but steady.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "background_cache.hpp"
#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic::drawing {
namespace {

cv::Mat make_ir_background(cv::Size size, double level, std::uint64_t seed) {
  cv::RNG rng = make_rng(seed, Stream::ir_background);
  const cv::Mat large = smooth_noise(size, size.width / 5.0, rng);
  const cv::Mat medium = smooth_noise(size, 40.0, rng);
  const cv::Mat grain = grain_noise(size, rng);
  const double tilt = rng.uniform(-0.08, 0.08);  // a gentle gradient across the view
  cv::Mat out(size, CV_8U);
  for (int y = 0; y < size.height; ++y) {
    const auto* l = large.ptr<float>(y);
    const auto* m = medium.ptr<float>(y);
    const auto* g = grain.ptr<float>(y);
    auto* o = out.ptr<std::uint8_t>(y);
    const double row = level * (1.0 + tilt * (static_cast<double>(y) / size.height - 0.5));
    for (int x = 0; x < size.width; ++x) {
      o[x] =
          cv::saturate_cast<std::uint8_t>(row + level * (0.10 * l[x] + 0.04 * m[x]) + 0.8 * g[x]);
    }
  }
  return out;
}

// Draws `canvas` (values 0..255 standing for 0..amplitude grey levels) onto
// the frame, softened by sigma.
void add_canvas(cv::Mat& frame, const Canvas& canvas, double sigma, double amplitude) {
  if (canvas.roi().empty()) {
    return;
  }
  add_grey(frame, canvas.roi(), canvas.field(sigma), static_cast<float>(amplitude));
}

cv::Scalar level_of(double share) { return cv::Scalar(255.0 * std::clamp(share, 0.0, 1.0)); }

}  // namespace

cv::Mat ir_background(cv::Size size, double level, std::uint64_t seed) {
  return cached_background(size, level, seed,
                           [&] { return make_ir_background(size, level, seed); });
}

void draw_ir_distractor(cv::Mat& frame, const Distractor& d, std::size_t index, std::uint64_t seed,
                        double background_level) {
  cv::RNG rng = make_rng(seed, Stream::distractor, index);
  const double s = std::max(d.size_px, 4.0);
  const cv::Point2d c = d.centre_px;
  const cv::Rect roi = distractor_roi(frame.size(), d);
  if (roi.empty()) {
    return;
  }
  switch (d.kind) {
    case DistractorKind::sun_glare: {
      // Sunlit ground: a soft, irregular patch only a little above the background.
      const Canvas patch = sun_glare_shape(roi, c, s, rng);
      add_canvas(frame, patch, 0.1 * s, rng.uniform(20.0, 28.0));
      break;
    }
    case DistractorKind::white_shirt: {
      // A person, upright: warm head and hands, faint shirt and legs.
      Canvas person(roi);
      const double top = c.y - 0.5 * s;
      const cv::Point2d neck(c.x, top + 0.19 * s);
      const cv::Point2d hip(c.x, top + 0.55 * s);
      const double shoulder = 0.16 * s;
      person.line({c.x - 0.06 * s, hip.y}, {c.x - 0.08 * s, top + s - 0.03 * s}, 0.1 * s,
                  level_of(0.5));
      person.line({c.x + 0.06 * s, hip.y}, {c.x + 0.08 * s, top + s - 0.03 * s}, 0.1 * s,
                  level_of(0.5));
      person.polygon({{c.x - shoulder, neck.y},
                      {c.x + shoulder, neck.y},
                      {c.x + 0.13 * s, hip.y},
                      {c.x - 0.13 * s, hip.y}},
                     level_of(0.55));
      person.line({c.x - shoulder, neck.y + 0.02 * s}, {c.x - 0.2 * s, top + 0.5 * s}, 0.07 * s,
                  level_of(0.6));
      person.line({c.x + shoulder, neck.y + 0.02 * s}, {c.x + 0.2 * s, top + 0.5 * s}, 0.07 * s,
                  level_of(0.6));
      person.circle({c.x, top + 0.09 * s}, 0.085 * s, level_of(1.0));
      add_canvas(frame, person, 0.015 * s + 0.5, 30.0);
      break;
    }
    case DistractorKind::car: {
      // A car in the sun: a faint body, dimmer glass, warmer tyres and bonnet.
      Canvas car(roi);
      const double w = s;
      const double h = 0.42 * s;
      const double left = c.x - 0.5 * w;
      const double bottom = c.y + 0.5 * h;
      car.polygon({{left, bottom - 0.12 * h},
                   {left + 0.02 * w, bottom - 0.55 * h},
                   {left + 0.25 * w, bottom - 0.6 * h},
                   {left + 0.36 * w, bottom - h},
                   {left + 0.72 * w, bottom - h},
                   {left + 0.84 * w, bottom - 0.6 * h},
                   {left + w, bottom - 0.52 * h},
                   {left + w, bottom - 0.12 * h}},
                  level_of(0.4));
      car.polygon({{left + 0.29 * w, bottom - 0.6 * h},
                   {left + 0.38 * w, bottom - 0.92 * h},
                   {left + 0.7 * w, bottom - 0.92 * h},
                   {left + 0.8 * w, bottom - 0.6 * h}},
                  level_of(0.22));
      car.ellipse({left + 0.12 * w, bottom - 0.38 * h}, {0.1 * w, 0.14 * h}, 0.0, level_of(0.75));
      car.circle({left + 0.22 * w, bottom - 0.12 * h}, 0.11 * w, level_of(0.9));
      car.circle({left + 0.78 * w, bottom - 0.12 * h}, 0.11 * w, level_of(0.9));
      add_canvas(frame, car, 0.012 * s + 0.5, 32.0);
      break;
    }
    case DistractorKind::puddle: {
      // Water reflects the cold sky: slightly darker than the ground, with
      // faint glints where the sun's reflection leaks through the filter.
      Canvas surface(roi);
      surface.ellipse(c, {0.5 * s, 0.16 * s}, rng.uniform(-8.0, 8.0));
      add_canvas(frame, surface, 0.03 * s + 0.5, -0.25 * background_level);
      Canvas glints(roi);
      const int count = 2 + static_cast<int>(rng.uniform(0, 3));
      for (int i = 0; i < count; ++i) {
        // One draw per statement, in the order GCC took them, so that every
        // compiler draws the same glints.
        const double major = rng.uniform(0.04, 0.09) * s;
        const double minor = rng.uniform(0.01, 0.025) * s + 0.7;
        const double offset_y = rng.uniform(-0.07, 0.07) * s;
        const double offset_x = rng.uniform(-0.3, 0.3) * s;
        glints.ellipse(c + cv::Point2d(offset_x, offset_y), {major, minor}, 0.0);
      }
      add_canvas(frame, glints, 0.6, rng.uniform(22.0, 30.0));
      break;
    }
    case DistractorKind::hot_object: {
      // An engine or heater: as bright as a flame core, compact and round,
      // and perfectly steady (nothing here depends on the frame).
      Canvas disc(roi);
      disc.circle(c, 0.5 * s);
      cv::Mat field = disc.field(0.03 * s + 0.5);
      cv::Mat glow = field.clone();
      soften(glow, 0.12 * s + 1.0);
      // The 50% contour stays at the disc's edge.
      cv::Mat intensity = cv::max(field, 0.3 * glow);
      add_grey(frame, roi, intensity, static_cast<float>(200.0 - background_level));
      break;
    }
  }
}

}  // namespace firetrack::synthetic::drawing
