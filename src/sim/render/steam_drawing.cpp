// The steam plume drawn from its puffs: their optical depths summed on a
// half-resolution grid (the puffs are soft; it costs a quarter), then
// composited as 1 - exp(-depth) of the plume's colour.

#include "steam_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "firetrack/synthetic/drawing.hpp"
#include "jet_drawing.hpp"

namespace firetrack::sim::render {
namespace {

namespace syn = synthetic::drawing;

constexpr int kGridFactor = 2;
// A puff is a Gaussian ball whose half-width (radius_m) is two standard
// deviations: its depth falls to e^-2 of the centre's there.
constexpr double kSigmaPerRadius = 0.5;
constexpr double kReachSigmas = 3.0;
// Condensed steam is white, as a cloud under the same sky (the foam's grey
// level in jet_drawing); the smoke of doused wood a mid grey.
const cv::Vec3f kSteamColour(226.0F, 228.0F, 228.0F);
const cv::Vec3f kSmokeColour(132.0F, 136.0F, 140.0F);

struct ProjectedPuff {
  cv::Point2d pixel_px;
  double sigma_px;
  double depth;
  double smoke_share;
};

}  // namespace

void draw_steam(cv::Mat& frame, const CameraView& view, const std::vector<RenderedSteamPuff>& puffs,
                const Sunlight& sun) {
  if (puffs.empty()) return;
  std::vector<ProjectedPuff> projected;
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  const double limit_px = 2.0 * std::max(frame.cols, frame.rows);
  for (const RenderedSteamPuff& puff : puffs) {
    const auto at = view.project(puff.centre_m);
    if (!at || !(at->depth_m > 0.0)) continue;
    const double sigma_px = kSigmaPerRadius * puff.radius_m * view.focal_px() / at->depth_m;
    if (!(sigma_px > 0.25) || sigma_px > limit_px) continue;
    const double reach = kReachSigmas * sigma_px;
    x0 = std::min(x0, at->pixel_px.x - reach);
    x1 = std::max(x1, at->pixel_px.x + reach);
    y0 = std::min(y0, at->pixel_px.y - reach);
    y1 = std::max(y1, at->pixel_px.y + reach);
    projected.push_back({at->pixel_px, sigma_px, puff.optical_depth, puff.smoke_share});
  }
  if (projected.empty()) return;
  const cv::Rect roi = syn::clip_roi(frame.size(), cv::Rect2d(x0, y0, x1 - x0, y1 - y0));
  if (roi.empty()) return;
  // Depth and smoke-weighted depth on the coarse grid over roi.
  const cv::Size grid((roi.width + kGridFactor - 1) / kGridFactor,
                      (roi.height + kGridFactor - 1) / kGridFactor);
  cv::Mat depth(grid, CV_32F, cv::Scalar(0.0));
  cv::Mat smoke(grid, CV_32F, cv::Scalar(0.0));
  for (const ProjectedPuff& puff : projected) {
    const double cx = (puff.pixel_px.x - roi.x) / kGridFactor;
    const double cy = (puff.pixel_px.y - roi.y) / kGridFactor;
    const double sigma = std::max(puff.sigma_px / kGridFactor, 0.5);
    const double reach = kReachSigmas * sigma;
    const int gx0 = std::max(0, static_cast<int>(std::floor(cx - reach)));
    const int gx1 = std::min(grid.width - 1, static_cast<int>(std::ceil(cx + reach)));
    const int gy0 = std::max(0, static_cast<int>(std::floor(cy - reach)));
    const int gy1 = std::min(grid.height - 1, static_cast<int>(std::ceil(cy + reach)));
    const double inverse = -0.5 / (sigma * sigma);
    for (int gy = gy0; gy <= gy1; ++gy) {
      auto* d = depth.ptr<float>(gy);
      auto* s = smoke.ptr<float>(gy);
      const double dy = gy + 0.5 - cy;
      for (int gx = gx0; gx <= gx1; ++gx) {
        const double dx = gx + 0.5 - cx;
        const auto add = static_cast<float>(puff.depth * std::exp((dx * dx + dy * dy) * inverse));
        d[gx] += add;
        s[gx] += add * static_cast<float>(puff.smoke_share);
      }
    }
  }
  // Opacity 1 - e^-depth; the smoke's share of it sets the grey.
  cv::Mat alpha(grid, CV_32F);
  cv::Mat mix(grid, CV_32F);
  for (int gy = 0; gy < grid.height; ++gy) {
    const auto* d = depth.ptr<float>(gy);
    const auto* s = smoke.ptr<float>(gy);
    auto* a = alpha.ptr<float>(gy);
    auto* m = mix.ptr<float>(gy);
    for (int gx = 0; gx < grid.width; ++gx) {
      a[gx] = 1.0F - std::exp(-d[gx]);
      m[gx] = d[gx] > 1e-6F ? s[gx] / d[gx] : 0.0F;
    }
  }
  cv::Mat alpha_full;
  cv::Mat mix_full;
  cv::resize(alpha, alpha_full, cv::Size(grid.width * kGridFactor, grid.height * kGridFactor), 0.0,
             0.0, cv::INTER_LINEAR);
  cv::resize(mix, mix_full, alpha_full.size(), 0.0, 0.0, cv::INTER_LINEAR);
  const cv::Rect inside(0, 0, roi.width, roi.height);
  const float lit = water_light(view, sun).thick;
  syn::blend_two_colours(frame, roi, alpha_full(inside), mix_full(inside), kSteamColour * lit,
                         kSmokeColour * lit);
}

}  // namespace firetrack::sim::render
