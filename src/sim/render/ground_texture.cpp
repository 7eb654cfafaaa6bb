// The incident's ground textures: built once from the seed, in ground
// coordinates, with the synthetic generator's noise fields and rasteriser.

#include "ground_texture.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::sim::render {
namespace {

namespace syn = synthetic::drawing;

// Tags of independent random streams (the generator's visible-ground stream
// with a distinct first argument each).
enum Tag : std::uint64_t { detail_tag = 0x51D1, macro_tag, ir_tag, patch_tag, skyline_tag };

// BGR factors of the ground's materials, each of grey value (eq 10) about 1,
// as in the synthetic generator's ground.
const cv::Vec3f kGrass(0.62F, 1.12F, 0.92F);
const cv::Vec3f kPaved(0.95F, 0.98F, 1.04F);
const cv::Vec3f kSoil(0.70F, 0.93F, 1.25F);

// A smooth random field of about unit standard deviation on a square tile of
// `size` texels that repeats seamlessly: features are size / cells across.
cv::Mat periodic_noise(int size, int cells, cv::RNG& rng) {
  cv::Mat coarse(cells, cells, CV_32F);
  rng.fill(coarse, cv::RNG::NORMAL, 0.0, 1.0);
  constexpr int kPad = 2;  // the cubic kernel's reach, in coarse cells
  cv::Mat wrapped;
  cv::copyMakeBorder(coarse, wrapped, kPad, kPad, kPad, kPad, cv::BORDER_WRAP);
  const int scale = size / cells;
  cv::Mat fine;
  cv::resize(wrapped, fine, cv::Size((cells + 2 * kPad) * scale, (cells + 2 * kPad) * scale), 0.0,
             0.0, cv::INTER_CUBIC);
  // Cubic interpolation of independent samples has a standard deviation of
  // about 0.75 (as smooth_noise).
  return fine(cv::Rect(kPad * scale, kPad * scale, size, size)) * (1.0 / 0.75);
}

void make_detail(GroundTextures& t, std::uint64_t seed) {
  constexpr int n = GroundTextures::kDetailTilePx;
  cv::RNG rng = syn::make_rng(seed, syn::Stream::visible_ground, detail_tag);
  const cv::Mat medium = periodic_noise(n, n / 16, rng);  // 0.8 m features
  const cv::Mat fine = periodic_noise(n, n / 4, rng);     // 0.2 m: tufts, gravel
  const cv::Mat grain = syn::grain_noise({n, n}, rng);    // a texel: 5 cm
  cv::Mat factor = 0.06 * medium + 0.07 * fine + 0.05 * grain;
  factor -= cv::mean(factor)[0];  // so that the coarsest levels are exactly neutral
  cv::Mat level;
  factor.convertTo(level, CV_8U, 128.0, 128.0);

  int width = 0;
  for (int k = 0; k < GroundTextures::kDetailLevels; ++k) {
    width += (n >> k) + 1;
  }
  t.detail_atlas.create(n + 1, width, CV_8U);
  t.detail_atlas.setTo(128);
  int x = 0;
  for (int k = 0; k < GroundTextures::kDetailLevels; ++k) {
    if (k > 0) {
      // Each level is its predecessor averaged over 2x2: exact for a tile
      // that repeats, and the levels line up on the ground.
      cv::Mat half;
      cv::resize(level, half, cv::Size(level.cols / 2, level.rows / 2), 0.0, 0.0, cv::INTER_AREA);
      level = half;
    }
    t.detail_level_x[static_cast<std::size_t>(k)] = x;
    cv::Mat padded;
    cv::copyMakeBorder(level, padded, 0, 1, 0, 1, cv::BORDER_WRAP);
    padded.copyTo(t.detail_atlas(cv::Rect(x, 0, padded.cols, padded.rows)));
    x += padded.cols;
  }
}

void make_macro(GroundTextures& t, double level, double ir_level, std::uint64_t seed) {
  constexpr int n = GroundTextures::kMacroPx;
  const double texel = GroundTextures::kMacroTexelM;
  const cv::Size size(n, n);
  cv::RNG rng = syn::make_rng(seed, syn::Stream::visible_ground, macro_tag);
  const cv::Mat large = syn::smooth_noise(size, 40.0 / texel, rng);
  const cv::Mat material = syn::smooth_noise(size, 22.0 / texel, rng);
  const cv::Mat medium = syn::smooth_noise(size, 4.0 / texel, rng);
  const double grass_bias = rng.uniform(-0.6, 0.6);
  t.macro_bgr.create(size, CV_8UC3);
  for (int y = 0; y < n; ++y) {
    const auto* l = large.ptr<float>(y);
    const auto* m = material.ptr<float>(y);
    const auto* d = medium.ptr<float>(y);
    auto* o = t.macro_bgr.ptr<std::uint8_t>(y);
    for (int x = 0; x < n; ++x, o += 3) {
      const float grass =
          std::clamp(0.5F + 1.2F * (m[x] + static_cast<float>(grass_bias)), 0.0F, 1.0F);
      const auto grey = static_cast<float>(level * (1.0 + 0.09 * l[x] + 0.05 * d[x]));
      for (int c = 0; c < 3; ++c) {
        o[c] =
            cv::saturate_cast<std::uint8_t>(grey * (kPaved[c] + (kGrass[c] - kPaved[c]) * grass));
      }
    }
  }

  // Larger patches (bare soil, worn or wet ground) and a few paved paths.
  cv::RNG patches = syn::make_rng(seed, syn::Stream::visible_ground, patch_tag);
  const double reach_px = 200.0 / texel;  // where the camera looks at all closely
  const cv::Point2d centre(0.5 * n, 0.5 * n);
  for (int i = 0; i < 320; ++i) {
    const cv::Point2d c = centre + cv::Point2d(patches.uniform(-reach_px, reach_px),
                                               patches.uniform(-reach_px, reach_px));
    const double r = patches.uniform(1.5, 6.0) / texel;
    syn::Canvas patch(
        syn::clip_roi(size, cv::Rect2d(c.x - 1.6 * r, c.y - 1.6 * r, 3.2 * r, 3.2 * r)));
    if (patch.roi().empty()) {
      continue;
    }
    patch.ellipse(c, {r, r * patches.uniform(0.4, 0.9)}, patches.uniform(0.0, 180.0));
    const double shade = level * patches.uniform(0.8, 1.15);
    const cv::Vec3f colour = (i % 2 == 0 ? kSoil : kGrass) * static_cast<float>(shade);
    syn::blend_colour(t.macro_bgr, patch.roi(), patch.field(0.25 * r), colour, 0.6F);
  }
  syn::Canvas paths(cv::Rect(0, 0, n, n));
  for (int i = 0; i < 3; ++i) {
    const double angle = patches.uniform(0.0, CV_PI);
    const cv::Point2d through =
        centre + cv::Point2d(patches.uniform(-0.5, 0.5), patches.uniform(-0.5, 0.5)) * reach_px;
    const cv::Point2d along(std::cos(angle) * n, std::sin(angle) * n);
    paths.line(through - along, through + along, patches.uniform(2.0, 4.0) / texel);
  }
  syn::blend_colour(t.macro_bgr, paths.roi(), paths.field(0.6),
                    kPaved * static_cast<float>(0.92 * level), 0.8F);

  // The IR background: dim and low in contrast (warmer where the sun heats
  // darker ground a little), on the same grid.
  cv::RNG ir = syn::make_rng(seed, syn::Stream::ir_background, ir_tag);
  const cv::Mat ir_large = syn::smooth_noise(size, 30.0 / texel, ir);
  const cv::Mat ir_medium = syn::smooth_noise(size, 5.0 / texel, ir);
  t.ir_grey.create(size, CV_8U);
  for (int y = 0; y < n; ++y) {
    const auto* a = ir_large.ptr<float>(y);
    const auto* b = ir_medium.ptr<float>(y);
    const auto* l = large.ptr<float>(y);
    auto* o = t.ir_grey.ptr<std::uint8_t>(y);
    for (int x = 0; x < n; ++x) {
      o[x] = cv::saturate_cast<std::uint8_t>(ir_level *
                                             (1.0 + 0.08 * a[x] + 0.04 * b[x] + 0.03 * l[x]));
    }
  }
}

void make_skyline(GroundTextures& t, std::uint64_t seed) {
  constexpr int bins = GroundTextures::kSkylineBins;
  t.skyline_sin_elevation.assign(bins, 0.0F);
  t.skyline_colour.assign(bins, cv::Vec3f(150.0F, 150.0F, 150.0F));
  cv::RNG rng = syn::make_rng(seed, syn::Stream::visible_ground, skyline_tag);
  int bin = 0;
  while (bin < bins) {
    const int width = static_cast<int>(rng.uniform(3.0, 16.0));  // 1.5 to 8 degrees
    const bool building = rng.uniform(0.0, 1.0) < 0.7;
    // Roofs a few degrees above the horizon; trees and gaps lower.
    const auto top =
        static_cast<float>(building ? rng.uniform(0.012, 0.06) : rng.uniform(0.0, 0.012));
    const auto grey =
        static_cast<float>(building ? rng.uniform(105.0, 175.0) : rng.uniform(70.0, 95.0));
    const cv::Vec3f colour = building ? cv::Vec3f(grey * 1.03F, grey, grey * 0.97F)
                                      : cv::Vec3f(grey * 0.75F, grey * 1.05F, grey * 0.85F);
    for (int i = 0; i < width && bin < bins; ++i, ++bin) {
      t.skyline_sin_elevation[static_cast<std::size_t>(bin)] = top;
      t.skyline_colour[static_cast<std::size_t>(bin)] = colour;
    }
  }
}

}  // namespace

GroundTextures make_ground_textures(double visible_level, double ir_level, std::uint64_t seed) {
  GroundTextures t;
  make_detail(t, seed);
  make_macro(t, visible_level, ir_level, seed);
  make_skyline(t, seed);
  return t;
}

}  // namespace firetrack::sim::render
