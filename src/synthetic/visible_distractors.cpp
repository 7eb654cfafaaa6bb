// Distractors as the visible camera sees them: bright and often white or
// specular, the things the jet detector must reject (paper §4).

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic::drawing {
namespace {

cv::Scalar bgr(cv::Vec3f c) { return {c[0], c[1], c[2]}; }

// An opaque object of several colours: a premultiplied colour canvas and its
// coverage, drawn together.
class Sprite {
 public:
  explicit Sprite(const cv::Rect& roi) : colour_(roi, CV_8UC3), alpha_(roi) {}
  void polygon(const std::vector<cv::Point2d>& points, cv::Vec3f c) {
    colour_.polygon(points, bgr(c));
    alpha_.polygon(points);
  }
  void ellipse(cv::Point2d centre, cv::Size2d half_axes, double angle, cv::Vec3f c) {
    colour_.ellipse(centre, half_axes, angle, bgr(c));
    alpha_.ellipse(centre, half_axes, angle);
  }
  void circle(cv::Point2d centre, double radius, cv::Vec3f c) {
    colour_.circle(centre, radius, bgr(c));
    alpha_.circle(centre, radius);
  }
  void line(cv::Point2d a, cv::Point2d b, double thickness, cv::Vec3f c) {
    colour_.line(a, b, thickness, bgr(c));
    alpha_.line(a, b, thickness);
  }
  void draw(cv::Mat& frame) const {
    if (!alpha_.roi().empty()) {
      blend_sprite(frame, alpha_.roi(), colour_.image(), alpha_.field(0.0));
    }
  }

 private:
  Canvas colour_;
  Canvas alpha_;
};

// A soft dark shadow on the ground.
void shadow(cv::Mat& frame, const cv::Rect& roi, cv::Point2d centre, cv::Size2d half_axes) {
  Canvas s(roi);
  s.ellipse(centre, half_axes, 0.0);
  blend_colour(frame, roi, s.field(0.3 * half_axes.height + 0.5), {18.0F, 22.0F, 22.0F}, 0.45F);
}

template <std::size_t N>
cv::Vec3f pick(cv::RNG& rng, const std::array<cv::Vec3f, N>& options) {
  return options[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(N)))];
}

void person(cv::Mat& frame, const cv::Rect& roi, cv::Point2d c, double s, cv::RNG& rng) {
  const cv::Vec3f shirt(236.0F, 238.0F, 240.0F);
  const cv::Vec3f shirt_shade(200.0F, 203.0F, 208.0F);
  const cv::Vec3f trousers = pick<3>(rng, {{{70, 42, 32}, {38, 38, 40}, {92, 128, 150}}});
  const cv::Vec3f skin = pick<3>(rng, {{{120, 150, 205}, {80, 110, 160}, {50, 70, 105}}});
  const cv::Vec3f hair(30.0F, 32.0F, 40.0F);
  const double top = c.y - 0.5 * s;
  const double neck = top + 0.19 * s;
  const double hip = top + 0.55 * s;
  const double feet = top + s - 0.03 * s;
  shadow(frame, roi, {c.x + 0.08 * s, top + s}, {0.2 * s, 0.04 * s});
  Sprite p(roi);
  p.line({c.x - 0.06 * s, hip}, {c.x - 0.08 * s, feet}, 0.11 * s, trousers);
  p.line({c.x + 0.06 * s, hip}, {c.x + 0.08 * s, feet}, 0.11 * s, trousers);
  p.ellipse({c.x - 0.09 * s, feet + 0.01 * s}, {0.06 * s, 0.025 * s}, 0.0, hair);
  p.ellipse({c.x + 0.09 * s, feet + 0.01 * s}, {0.06 * s, 0.025 * s}, 0.0, hair);
  p.line({c.x - 0.16 * s, neck + 0.03 * s}, {c.x - 0.21 * s, top + 0.5 * s}, 0.065 * s, skin);
  p.line({c.x + 0.16 * s, neck + 0.03 * s}, {c.x + 0.21 * s, top + 0.5 * s}, 0.065 * s, skin);
  p.line({c.x - 0.16 * s, neck + 0.03 * s}, {c.x - 0.19 * s, top + 0.36 * s}, 0.08 * s, shirt);
  p.line({c.x + 0.16 * s, neck + 0.03 * s}, {c.x + 0.19 * s, top + 0.36 * s}, 0.08 * s, shirt);
  p.polygon({{c.x - 0.16 * s, neck},
             {c.x + 0.16 * s, neck},
             {c.x + 0.13 * s, hip},
             {c.x - 0.13 * s, hip}},
            shirt);
  p.polygon({{c.x + 0.07 * s, neck},
             {c.x + 0.16 * s, neck},
             {c.x + 0.13 * s, hip},
             {c.x + 0.06 * s, hip}},
            shirt_shade);
  p.circle({c.x, top + 0.09 * s}, 0.085 * s, skin);
  p.ellipse({c.x, top + 0.06 * s}, {0.085 * s, 0.05 * s}, 0.0, hair);
  p.draw(frame);
}

void car(cv::Mat& frame, const cv::Rect& roi, cv::Point2d c, double s, cv::RNG& rng) {
  const cv::Vec3f paint = pick<6>(rng, {{{35, 35, 170},
                                         {140, 70, 25},
                                         {180, 182, 185},
                                         {225, 228, 230},
                                         {40, 40, 42},
                                         {60, 110, 40}}});
  const cv::Vec3f glass(58.0F, 50.0F, 44.0F);
  const cv::Vec3f tyre(25.0F, 25.0F, 28.0F);
  const cv::Vec3f glint(255.0F, 255.0F, 255.0F);
  const double w = s;
  const double h = 0.42 * s;
  const double left = c.x - 0.5 * w;
  const double bottom = c.y + 0.5 * h;
  auto at = [&](double u, double v) { return cv::Point2d(left + u * w, bottom - v * h); };
  shadow(frame, roi, at(0.5, 0.0), {0.55 * w, 0.07 * h + 1.0});
  Sprite k(roi);
  k.polygon({at(0.0, 0.12), at(0.02, 0.55), at(0.25, 0.6), at(0.36, 1.0), at(0.72, 1.0),
             at(0.84, 0.6), at(1.0, 0.52), at(1.0, 0.12)},
            paint);
  k.polygon({at(0.0, 0.12), at(0.01, 0.32), at(1.0, 0.32), at(1.0, 0.12)}, paint * 0.72F);
  k.polygon({at(0.29, 0.6), at(0.38, 0.92), at(0.7, 0.92), at(0.8, 0.6)}, glass);
  k.line(at(0.545, 0.6), at(0.545, 0.92), 0.02 * w + 0.5, paint * 0.8F);
  // Specular glints: the windscreen, the roof line and the bonnet.
  k.polygon({at(0.33, 0.64), at(0.37, 0.64), at(0.44, 0.9), at(0.41, 0.9)}, glint);
  k.ellipse(at(0.55, 0.985), {0.1 * w, 0.012 * h + 0.6}, 0.0, glint);
  k.ellipse(at(0.14, 0.56), {0.05 * w, 0.015 * h + 0.6}, -4.0, glint);
  k.ellipse(at(0.03, 0.42), {0.02 * w, 0.05 * h}, 0.0, {235.0F, 240.0F, 240.0F});
  k.ellipse(at(0.985, 0.42), {0.012 * w, 0.05 * h}, 0.0, {40.0F, 40.0F, 200.0F});
  for (const double u : {0.22, 0.78}) {
    k.circle(at(u, 0.12), 0.11 * w, tyre);
    k.circle(at(u, 0.12), 0.05 * w, {140.0F, 140.0F, 145.0F});
  }
  k.draw(frame);
}

void puddle(cv::Mat& frame, const cv::Rect& roi, cv::Point2d c, double s, cv::RNG& rng) {
  const double angle = rng.uniform(-8.0, 8.0);
  Canvas surface(roi);
  surface.ellipse(c, {0.5 * s, 0.16 * s}, angle);
  blend_colour(frame, roi, surface.field(0.03 * s + 0.5), {80.0F, 70.0F, 62.0F}, 0.9F);
  Canvas sky(roi);
  sky.ellipse(c + cv::Point2d(rng.uniform(-0.15, 0.15) * s, 0.0), {0.25 * s, 0.07 * s}, angle);
  blend_colour(frame, roi, sky.field(0.05 * s + 0.5), {160.0F, 145.0F, 130.0F}, 0.5F);
  Canvas glints(roi);
  const int count = 2 + static_cast<int>(rng.uniform(0, 3));
  for (int i = 0; i < count; ++i) {
    // One draw per statement, in the order GCC took them, so that every
    // compiler draws the same glints.
    const double major = rng.uniform(0.04, 0.09) * s;
    const double minor = rng.uniform(0.01, 0.025) * s + 0.7;
    const double offset_y = rng.uniform(-0.07, 0.07) * s;
    const double offset_x = rng.uniform(-0.3, 0.3) * s;
    glints.ellipse(c + cv::Point2d(offset_x, offset_y), {major, minor}, angle);
  }
  blend_colour(frame, roi, glints.field(0.6), {252.0F, 252.0F, 250.0F}, 1.0F);
}

void box(cv::Mat& frame, const cv::Rect& roi, cv::Point2d c, double s) {
  // An engine, a heater: an ordinary dull object with the filter out.
  const double w = s;
  const double h = 0.6 * s;
  const cv::Point2d tl(c.x - 0.5 * w, c.y - 0.5 * h);
  shadow(frame, roi, {c.x + 0.05 * w, c.y + 0.5 * h}, {0.55 * w, 0.08 * h + 1.0});
  Sprite b(roi);
  b.polygon({tl, tl + cv::Point2d(w, 0.0), tl + cv::Point2d(w, h), tl + cv::Point2d(0.0, h)},
            {62.0F, 66.0F, 70.0F});
  b.polygon({tl, tl + cv::Point2d(w, 0.0), tl + cv::Point2d(0.9 * w, 0.2 * h),
             tl + cv::Point2d(0.1 * w, 0.2 * h)},
            {96.0F, 100.0F, 104.0F});
  for (int i = 0; i < 4; ++i) {
    const double y = tl.y + (0.38 + 0.14 * i) * h;
    b.line({tl.x + 0.2 * w, y}, {tl.x + 0.8 * w, y}, 0.03 * h + 0.6, {35.0F, 35.0F, 38.0F});
  }
  b.draw(frame);
}

}  // namespace

void draw_visible_distractor(cv::Mat& frame, const Distractor& d, std::size_t index,
                             std::uint64_t seed) {
  cv::RNG rng = make_rng(seed, Stream::distractor, index);
  const double s = std::max(d.size_px, 4.0);
  const cv::Point2d c = d.centre_px;
  const cv::Rect roi = distractor_roi(frame.size(), d);
  if (roi.empty()) {
    return;
  }
  switch (d.kind) {
    case DistractorKind::sun_glare: {
      const Canvas patch = sun_glare_shape(roi, c, s, rng);
      blend_colour(frame, roi, patch.field(0.1 * s), {246.0F, 250.0F, 255.0F}, 1.1F);
      break;
    }
    case DistractorKind::white_shirt:
      person(frame, roi, c, s, rng);
      break;
    case DistractorKind::car:
      car(frame, roi, c, s, rng);
      break;
    case DistractorKind::puddle:
      puddle(frame, roi, c, s, rng);
      break;
    case DistractorKind::hot_object:
      box(frame, roi, c, s);
      break;
  }
}

}  // namespace firetrack::synthetic::drawing
