#include "landing_workspace.hpp"

#include <algorithm>
#include <cmath>

#include "grey_frames.hpp"

namespace firetrack::vision::detail {

namespace {

FrameScales scales_for(const LandingDetectorParams& params, cv::Size frame_size) {
  FrameScales scales;
  scales.frame_size = frame_size;
  scales.rows_scale = frame_size.height / 720.0;
  scales.diagonal_px = std::hypot(frame_size.width, frame_size.height);
  scales.half_window = std::max(
      2, static_cast<int>(std::lround(params.window_half_width_px_at_720p * scales.rows_scale)));
  scales.band_half_width =
      std::max(scales.half_window + 2,
               static_cast<int>(std::lround(params.band_half_width_fraction * scales.diagonal_px)));
  scales.max_splash_radius_px = params.max_splash_radius_px_at_720p * scales.rows_scale;
  return scales;
}

}  // namespace

void LandingWorkspace::prepare(const LandingDetectorParams& params, cv::Size frame_size) {
  if (frame_size == scales.frame_size) return;
  scales = scales_for(params, frame_size);

  // The views: the grey frame (for BGR frames), its reduced copy, the
  // binary image and its labels.
  grey.create(frame_size, CV_8UC1);
  const cv::Size reduced_to = reduced_size(frame_size, params.reduction);
  reduced.create(reduced_to, CV_8UC1);
  regions.binary.create(reduced_to, CV_8UC1);
  regions.labels.create(reduced_to, CV_32S);

  // The trace: at most one step per row or column, its band and window
  // across.
  trace.window_grey.resize(static_cast<std::size_t>(2 * scales.half_window + 1));
  const auto trace_capacity = static_cast<std::size_t>(
      std::max({frame_size.width, frame_size.height, 2 * scales.band_half_width + 1}));
  for (std::vector<double>* buffer : {&trace.water_width_px, &trace.peak_grey, &trace.ground_grey,
                                      &trace.band_grey, &trace.sorted}) {
    buffer->reserve(trace_capacity);
  }
  trace.colours.reserve(trace_capacity);

  // The walk is at most a diagonal long; the trace's points are followed
  // by the path every 4 px.
  const auto walk_capacity = static_cast<std::size_t>(scales.diagonal_px) + 2;
  scales.points_capacity = trace_capacity + walk_capacity / 4 + 1;
  walk.offset.reserve(walk_capacity);
  walk.width.reserve(walk_capacity);
  walk.droplet.reserve(walk_capacity);
  walk.band.reserve(static_cast<std::size_t>(scales.band_half_width) + 2);

  // The splash search: its contrast map is at most this wide
  // (landing_splash.cpp).
  splash.smoothed.reserve(walk_capacity);
  splash.candidates.reserve(kMaxSplashCandidates);
  const auto map_side = static_cast<std::size_t>(
      2 * (std::ceil(2.0 * params.max_splash_radius_px_at_720p * scales.rows_scale) + 1) + 2);
  splash.map.reserve(map_side * map_side);
  splash.samples.reserve((map_side / 3 + 1) * (map_side / 3 + 1));
  splash.ring_sum.reserve(splash_ring_count(scales.max_splash_radius_px));
  splash.ring_count.reserve(splash_ring_count(scales.max_splash_radius_px));
}

}  // namespace firetrack::vision::detail
