// The visible frame's ground (textured grass, soil or asphalt in daylight,
// with a few larger patches) and flames as seen without the filter.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "background_cache.hpp"
#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic::drawing {
namespace {

// BGR factors of the ground's materials, each of grey value (eq 10) about 1.
const cv::Vec3f kGrass(0.62F, 1.12F, 0.92F);
const cv::Vec3f kPaved(0.95F, 0.98F, 1.04F);
const cv::Vec3f kSoil(0.70F, 0.93F, 1.25F);

cv::Mat make_visible_ground(cv::Size size, double level, std::uint64_t seed) {
  cv::RNG rng = make_rng(seed, Stream::visible_ground);
  const cv::Mat large = smooth_noise(size, size.width / 4.0, rng);
  const cv::Mat material = smooth_noise(size, size.width / 7.0, rng);
  const cv::Mat medium = smooth_noise(size, 16.0, rng);
  const cv::Mat fine = smooth_noise(size, 3.0, rng);
  const cv::Mat grain = grain_noise(size, rng);
  const cv::Mat tint = grain_noise(size, rng);
  // How much of the view is grass rather than paving, for this seed.
  const double grass_bias = rng.uniform(-0.6, 0.6);
  cv::Mat out(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    const auto* l = large.ptr<float>(y);
    const auto* m = material.ptr<float>(y);
    const auto* d = medium.ptr<float>(y);
    const auto* f = fine.ptr<float>(y);
    const auto* g = grain.ptr<float>(y);
    const auto* t = tint.ptr<float>(y);
    auto* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < size.width; ++x, o += 3) {
      const float grass =
          std::clamp(0.5F + 1.2F * (m[x] + static_cast<float>(grass_bias)), 0.0F, 1.0F);
      const auto grey =
          static_cast<float>(level * (1.0 + 0.09 * l[x] + 0.06 * d[x] + 0.08 * f[x])) + 6.0F * g[x];
      for (int c = 0; c < 3; ++c) {
        const float factor = kPaved[c] + (kGrass[c] - kPaved[c]) * grass;
        o[c] = cv::saturate_cast<std::uint8_t>(grey * factor + 3.0F * t[x] * (c - 1.0F));
      }
    }
  }
  // A few larger patches: bare soil, worn or wet ground.
  const int patches = 3 + static_cast<int>(rng.uniform(0, 3));
  for (int i = 0; i < patches; ++i) {
    // One draw per statement, so that every compiler draws in the same order.
    const double centre_y = rng.uniform(0.0, 1.0) * size.height;
    const double centre_x = rng.uniform(0.0, 1.0) * size.width;
    const cv::Point2d c(centre_x, centre_y);
    const double r = rng.uniform(0.04, 0.10) * size.width;
    Canvas patch(clip_roi(size, cv::Rect2d(c.x - 1.6 * r, c.y - 1.6 * r, 3.2 * r, 3.2 * r)));
    if (patch.roi().empty()) {
      continue;
    }
    const double angle_deg = rng.uniform(0.0, 180.0);
    const double minor_r = r * rng.uniform(0.4, 0.8);
    patch.ellipse(c, {r, minor_r}, angle_deg);
    const double shade = level * rng.uniform(0.8, 1.15);
    const cv::Vec3f colour = (i % 2 == 0 ? kSoil : kGrass) * static_cast<float>(shade);
    blend_colour(out, patch.roi(), patch.field(0.25 * r), colour, 0.6F);
  }
  return out;
}

}  // namespace

cv::Mat visible_ground(cv::Size size, double level, std::uint64_t seed) {
  return cached_background(size, level, seed,
                           [&] { return make_visible_ground(size, level, seed); });
}

void draw_visible_flame(cv::Mat& frame, const Flame& flame, const FlameFields& fields) {
  if (fields.roi.empty()) {
    return;
  }
  // Opaque over the body, nothing of the IR glow's tail; orange at the edges,
  // yellow-white in the core.
  cv::Mat alpha = (fields.intensity - 0.12) * 2.5;
  const auto scale =
      static_cast<float>(std::clamp(flame.peak_intensity / 240.0, 0.3, 1.0) * fields.brightness);
  const cv::Vec3f outer = cv::Vec3f(30.0F, 120.0F, 240.0F) * scale;
  const cv::Vec3f inner = cv::Vec3f(150.0F, 232.0F, 255.0F) * scale;
  blend_two_colours(frame, fields.roi, alpha, fields.core, outer, inner);
}

}  // namespace firetrack::synthetic::drawing
