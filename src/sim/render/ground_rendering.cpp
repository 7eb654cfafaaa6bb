// Ground and sky by ray casting onto the ground plane (z = 0): cheap enough
// per pixel for the detail, the rest on a coarse grid.

#include "ground_rendering.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace firetrack::sim::render {
namespace {

// Rays descending less steeply than this (about 0.2 degrees) see the sky:
// their ground point lies kilometres away, lost in the haze anyway.
constexpr float kMinSinDepression = 0.0035F;
// Aerial perspective: the ground fades into the horizon's haze beyond
// kHazeStartM, by 1 - exp(-(d - start) / scale).
constexpr double kHazeStartM = 100.0;
constexpr double kHazeScaleM = 700.0;
constexpr double kTwoPi = 6.283185307179586;

// The per-pixel loop is compiled for AVX2 as well where the compiler can
// dispatch at run time (it is 2x faster there), baseline elsewhere.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define FIRETRACK_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FIRETRACK_VECTOR_CLONES
#endif

struct RayCaster {
  float r[3][3];  // world_from_camera rotation
  float ox, oy, height;
  explicit RayCaster(const CameraView& view) {
    const Eigen::Matrix3d& m = view.world_from_camera_rotation();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        r[i][j] = static_cast<float>(m(i, j));
      }
    }
    ox = static_cast<float>(view.centre_m().x());
    oy = static_cast<float>(view.centre_m().y());
    height = static_cast<float>(view.centre_m().z());
  }
};

// The coarse grid: macro texture coordinates, haze, and sky directions.
void cast_low(const CameraView& view, GroundBuffers& b) {
  const RayMap& rays = view.rays();
  const cv::Size size = rays.low_normalised_x.size();
  b.low_map_x.create(size, CV_32F);
  b.low_map_y.create(size, CV_32F);
  b.low_rays.resize(static_cast<std::size_t>(size.area()));
  const RayCaster c(view);
  const float to_texel = static_cast<float>(1.0 / GroundTextures::kMacroTexelM);
  const float origin = 0.5F * GroundTextures::kMacroPx - 0.5F;
  std::size_t index = 0;
  for (int y = 0; y < size.height; ++y) {
    const auto* nx = rays.low_normalised_x.ptr<float>(y);
    const auto* ny = rays.low_normalised_y.ptr<float>(y);
    const auto* in = rays.low_inverse_norm.ptr<float>(y);
    auto* mx = b.low_map_x.ptr<float>(y);
    auto* my = b.low_map_y.ptr<float>(y);
    for (int x = 0; x < size.width; ++x, ++index) {
      GroundBuffers::LowRay& ray = b.low_rays[index];
      const float rx = c.r[0][0] * nx[x] + c.r[0][1] * ny[x] + c.r[0][2];
      const float ry = c.r[1][0] * nx[x] + c.r[1][1] * ny[x] + c.r[1][2];
      const float rz = c.r[2][0] * nx[x] + c.r[2][1] * ny[x] + c.r[2][2];
      const float sin_depression = -rz * in[x];
      mx[x] = origin;
      my[x] = origin;
      if (!(sin_depression > kMinSinDepression) || !(c.height > 0.0F)) {
        ray.haze = -1.0F;
        ray.sin_elevation = std::isnan(sin_depression) ? 0.0F : -sin_depression;
        double azimuth = std::atan2(static_cast<double>(ry), static_cast<double>(rx));
        azimuth = std::isnan(azimuth) ? 0.0 : azimuth + (azimuth < 0.0 ? kTwoPi : 0.0);
        ray.azimuth_bin =
            std::clamp(static_cast<int>(azimuth / kTwoPi * GroundTextures::kSkylineBins), 0,
                       GroundTextures::kSkylineBins - 1);
        continue;
      }
      const float t = c.height / -rz;
      mx[x] = origin + to_texel * (c.ox + t * rx);
      my[x] = origin + to_texel * (c.oy + t * ry);
      const double slant_m = t / in[x];
      ray.haze = static_cast<float>(
          slant_m > kHazeStartM ? 1.0 - std::exp(-(slant_m - kHazeStartM) / kHazeScaleM) : 0.0);
    }
  }
}

// Full resolution: where each pixel reads the detail atlas, as the
// fixed-point maps cv::remap takes (integer texel, and a 5-bit fraction on
// each axis). The level is the one whose texel matches the pixel's footprint
// on the ground (the geometric mean of its extent across and along the ray),
// which depends only on where the camera is, so level boundaries stay put on
// the ground. Branch-free, with each level's scale taken from float
// exponent bits, so that the compiler vectorises it: it runs for every pixel
// of every frame.
FIRETRACK_VECTOR_CLONES
void cast_detail_row(const float* nx, const float* ny, const float* nr, int width,
                     const RayCaster& c, float footprint_factor, float min_sin_depression,
                     std::int16_t* xy, std::uint16_t* fraction) {
  constexpr std::int32_t kTop = GroundTextures::kDetailLevels - 1;
  constexpr float kTile = GroundTextures::kDetailTilePx;
  constexpr float kSub = cv::INTER_TAB_SIZE;  // remap's fractions per texel
  constexpr std::int32_t kSubBits = 5;
  static_assert(cv::INTER_TAB_SIZE == 1 << kSubBits);
  // Keeps texel coordinates inside int range; the offset makes them
  // positive, a multiple of every level's period.
  constexpr float kLimit = 3.0e7F;
  constexpr std::int32_t kPositive = 1 << 26;
  const float scale0 = kSub / static_cast<float>(GroundTextures::kDetailTexelM);
  const std::int32_t one_bits = std::bit_cast<std::int32_t>(1.0F);
  for (int x = 0; x < width; ++x) {
    const float n = nr[x];
    const float rx = c.r[0][0] * nx[x] + c.r[0][1] * ny[x] + c.r[0][2];
    const float ry = c.r[1][0] * nx[x] + c.r[1][1] * ny[x] + c.r[1][2];
    const float descent = -(c.r[2][0] * nx[x] + c.r[2][1] * ny[x] + c.r[2][2]);
    const bool ground = descent > min_sin_depression * n;  // false for NaN
    const float q = 1.0F / (ground ? descent : 1.0F);
    const float t = c.height * q;
    // footprint^2 * 2 / texel0^2: level k from 4^k, that is from a
    // footprint of texel_k / sqrt(2).
    const float footprint = footprint_factor * (n * n * n) * (q * q * q);
    std::int32_t k = ((std::bit_cast<std::int32_t>(footprint) >> 23) - 127) >> 1;
    k = k < 0 ? 0 : k;
    k = k > kTop ? kTop : k;
    k = ground ? k : kTop;                                          // the 1x1 level: neutral grey
    const float down = std::bit_cast<float>(one_bits - (k << 23));  // 2^-k
    // Level k's texel j averages level 0's from j 2^k: its centre lies
    // (2^k - 1) / 2 level-0 texels further on.
    const float bias = 0.5F * kSub * (1.0F - down);
    const float u = std::min(std::max((c.ox + t * rx) * scale0 * down - bias, -kLimit), kLimit);
    const float v = std::min(std::max((c.oy + t * ry) * scale0 * down - bias, -kLimit), kLimit);
    // Into the tile's first period (a truncation toward zero below the
    // offset would err by one fraction, 1/32 texel).
    const std::int32_t mask = static_cast<std::int32_t>(kSub * kTile * down) - 1;
    const std::int32_t iu = (static_cast<std::int32_t>(u) + kPositive) & mask;
    const std::int32_t iv = (static_cast<std::int32_t>(v) + kPositive) & mask;
    // Levels sit in the atlas from column 2 kTile - 2 tile_k + k.
    const std::int32_t column = static_cast<std::int32_t>(2.0F * kTile * (1.0F - down)) + k;
    xy[2 * x] = static_cast<std::int16_t>((iu >> kSubBits) + column);
    xy[2 * x + 1] = static_cast<std::int16_t>(iv >> kSubBits);
    constexpr std::int32_t kFraction = (1 << kSubBits) - 1;
    fraction[x] = static_cast<std::uint16_t>(((iv & kFraction) << kSubBits) | (iu & kFraction));
  }
}

void cast_detail(const CameraView& view, GroundBuffers& b) {
  static_assert(GroundTextures::kDetailTilePx == 1024 && GroundTextures::kDetailLevels == 11,
                "cast_detail_row's atlas layout");
  const RayMap& rays = view.rays();
  const cv::Size size = rays.normalised_x.size();
  b.map_xy.create(size, CV_16SC2);
  b.map_fraction.create(size, CV_16UC1);
  const RayCaster c(view);
  const double texel0 = GroundTextures::kDetailTexelM;
  const auto footprint_factor = static_cast<float>(
      2.0 * c.height * c.height / (view.focal_px() * view.focal_px() * texel0 * texel0));
  // A camera not above the ground sees no ground at all.
  const float min_sin_depression =
      c.height > 0.0F ? kMinSinDepression : std::numeric_limits<float>::infinity();
  for (int y = 0; y < size.height; ++y) {
    cast_detail_row(rays.normalised_x.ptr<float>(y), rays.normalised_y.ptr<float>(y),
                    rays.norm.ptr<float>(y), size.width, c, footprint_factor, min_sin_depression,
                    b.map_xy.ptr<std::int16_t>(y), b.map_fraction.ptr<std::uint16_t>(y));
  }
}

cv::Vec3f mix(const cv::Vec3f& a, const cv::Vec3f& b, float w) { return a + (b - a) * w; }

}  // namespace

void render_visible_ground(const CameraView& view, const GroundTextures& t, double ground_level,
                           GroundBuffers& b, cv::Mat& out) {
  cast_low(view, b);
  cv::remap(t.macro_bgr, b.low_bgr, b.low_map_x, b.low_map_y, cv::INTER_LINEAR,
            cv::BORDER_REFLECT_101);
  // Haze and sky relative to the daylight exposure of the ground.
  const auto exposure = static_cast<float>(ground_level / 95.0);
  const cv::Vec3f haze = cv::Vec3f(200.0F, 196.0F, 190.0F) * exposure;
  const cv::Vec3f zenith = cv::Vec3f(228.0F, 182.0F, 138.0F) * exposure;
  std::size_t index = 0;
  for (int y = 0; y < b.low_bgr.rows; ++y) {
    auto* p = b.low_bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < b.low_bgr.cols; ++x, ++index) {
      const GroundBuffers::LowRay& ray = b.low_rays[index];
      if (ray.haze == 0.0F) {
        continue;
      }
      cv::Vec3f colour;
      if (ray.haze > 0.0F) {
        colour = mix(cv::Vec3f(p[x][0], p[x][1], p[x][2]), haze, ray.haze);
      } else {
        const auto bin = static_cast<std::size_t>(ray.azimuth_bin);
        const float e = ray.sin_elevation;
        if (e < t.skyline_sin_elevation[bin]) {
          // Distant buildings, half lost in the haze.
          colour = mix(t.skyline_colour[bin] * exposure, haze, 0.45F);
        } else {
          colour = mix(haze, zenith, std::pow(std::clamp(e / 0.45F, 0.0F, 1.0F), 0.7F));
        }
      }
      p[x] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(colour[0]),
                       cv::saturate_cast<std::uint8_t>(colour[1]),
                       cv::saturate_cast<std::uint8_t>(colour[2]));
    }
  }
  cv::resize(b.low_bgr, b.upscaled, out.size(), 0.0, 0.0, cv::INTER_LINEAR);

  cast_detail(view, b);
  cv::remap(t.detail_atlas, b.detail, b.map_xy, b.map_fraction, cv::INTER_LINEAR,
            cv::BORDER_REPLICATE);
  cv::cvtColor(b.detail, b.detail_bgr, cv::COLOR_GRAY2BGR);
  cv::multiply(b.upscaled, b.detail_bgr, out, 1.0 / 128.0);
}

void darken_wet_ground(const RenderedWetGround& wet, double wet_brightness, GroundBuffers& b,
                       cv::Mat& out) {
  if (wet.wetness.empty() || !(wet.cell_m > 0.0) || b.low_map_x.empty()) return;
  // The coarse grid's macro texel coordinates back to ground metres, and
  // on to the wet map's cells (the sky reads outside it: dry).
  const cv::Size size = b.low_map_x.size();
  b.low_wet_x.create(size, CV_32F);
  b.low_wet_y.create(size, CV_32F);
  const double texel_m = GroundTextures::kMacroTexelM;
  const double origin = 0.5 * GroundTextures::kMacroPx - 0.5;
  const double per_cell = 1.0 / wet.cell_m;
  std::size_t index = 0;
  for (int y = 0; y < size.height; ++y) {
    const auto* mx = b.low_map_x.ptr<float>(y);
    const auto* my = b.low_map_y.ptr<float>(y);
    auto* wx = b.low_wet_x.ptr<float>(y);
    auto* wy = b.low_wet_y.ptr<float>(y);
    for (int x = 0; x < size.width; ++x, ++index) {
      if (b.low_rays[index].haze < 0.0F) {
        wx[x] = -2.0F;
        wy[x] = -2.0F;
        continue;
      }
      wx[x] = static_cast<float>(((mx[x] - origin) * texel_m - wet.origin_m.x()) * per_cell);
      wy[x] = static_cast<float>(((my[x] - origin) * texel_m - wet.origin_m.y()) * per_cell);
    }
  }
  cv::remap(wet.wetness, b.low_wet, b.low_wet_x, b.low_wet_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(0.0));
  if (cv::countNonZero(b.low_wet > 0.0F) == 0) return;
  cv::resize(b.low_wet, b.wet, out.size(), 0.0, 0.0, cv::INTER_LINEAR);
  const auto darkening = static_cast<float>(1.0 - std::clamp(wet_brightness, 0.0, 1.0));
  for (int y = 0; y < out.rows; ++y) {
    const auto* w = b.wet.ptr<float>(y);
    auto* p = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (!(w[x] > 0.0F)) continue;
      const float keep = 1.0F - darkening * std::min(w[x], 1.0F);
      for (int c = 0; c < 3; ++c) {
        p[x][c] = cv::saturate_cast<std::uint8_t>(static_cast<float>(p[x][c]) * keep);
      }
    }
  }
}

void render_ir_ground(const CameraView& view, const GroundTextures& t, double background_level,
                      GroundBuffers& b, cv::Mat& out) {
  cast_low(view, b);
  cv::remap(t.ir_grey, b.low_grey, b.low_map_x, b.low_map_y, cv::INTER_LINEAR,
            cv::BORDER_REFLECT_101);
  // The clear sky is cold in the 4.2-4.5 um band; buildings and the haze
  // near the horizon a little below the ground.
  const auto sky = static_cast<float>(0.45 * background_level);
  const auto haze = static_cast<float>(0.8 * background_level);
  const auto buildings = static_cast<float>(0.9 * background_level);
  std::size_t index = 0;
  for (int y = 0; y < b.low_grey.rows; ++y) {
    auto* p = b.low_grey.ptr<std::uint8_t>(y);
    for (int x = 0; x < b.low_grey.cols; ++x, ++index) {
      const GroundBuffers::LowRay& ray = b.low_rays[index];
      if (ray.haze == 0.0F) {
        continue;
      }
      float value = 0.0F;
      if (ray.haze > 0.0F) {
        value = p[x] + (haze - p[x]) * ray.haze;
      } else {
        const auto bin = static_cast<std::size_t>(ray.azimuth_bin);
        value = ray.sin_elevation < t.skyline_sin_elevation[bin]
                    ? buildings
                    : haze + (sky - haze) * std::clamp(ray.sin_elevation / 0.2F, 0.0F, 1.0F);
      }
      p[x] = cv::saturate_cast<std::uint8_t>(value);
    }
  }
  cv::resize(b.low_grey, out, out.size(), 0.0, 0.0, cv::INTER_LINEAR);
}

}  // namespace firetrack::sim::render
