#include "landing_ridge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace firetrack::vision::detail {

namespace {

constexpr double kDirectionStepDeg = 2.0;
constexpr double kCrossStepPx = 0.5;
// The direction follows the chord over this many crest points (a bowed
// jet's direction changes slowly; single crests wander by a pixel).
constexpr std::size_t kDirectionChordPoints = 10;
// The running median of the crest's height over this many points.
constexpr std::size_t kRunningPoints = 25;

bool inside(const cv::Mat& image, const cv::Point2d& p, double margin) {
  return p.x >= margin && p.y >= margin && p.x <= image.cols - 1 - margin &&
         p.y <= image.rows - 1 - margin;
}

// Bilinear grey at p, clamped to the image.
double sample(const cv::Mat& grey, const cv::Point2d& p) {
  const double x = std::clamp(p.x, 0.0, grey.cols - 1.0);
  const double y = std::clamp(p.y, 0.0, grey.rows - 1.0);
  const int x0 = std::min(static_cast<int>(x), grey.cols - 2 < 0 ? 0 : grey.cols - 2);
  const int y0 = std::min(static_cast<int>(y), grey.rows - 2 < 0 ? 0 : grey.rows - 2);
  const int x1 = std::min(x0 + 1, grey.cols - 1);
  const int y1 = std::min(y0 + 1, grey.rows - 1);
  const double fx = x - x0;
  const double fy = y - y0;
  const auto at = [&](int row, int col) { return static_cast<double>(grey.at<uchar>(row, col)); };
  return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x1)) +
         fy * ((1 - fx) * at(y1, x0) + fx * at(y1, x1));
}

// Bilinear grey at p, for p with 0 <= x < cols - 1 and 0 <= y < rows - 1
// (where sample() clamps nothing): the same value, without the clamps, for
// the ridge's many samples well inside the frame.
double sample_inside(const cv::Mat& grey, const cv::Point2d& p) {
  const int x0 = static_cast<int>(p.x);
  const int y0 = static_cast<int>(p.y);
  const double fx = p.x - x0;
  const double fy = p.y - y0;
  const uchar* row0 = grey.ptr<uchar>(y0) + x0;
  const uchar* row1 = row0 + grey.step[0];
  return (1 - fy) * ((1 - fx) * static_cast<double>(row0[0]) + fx * static_cast<double>(row0[1])) +
         fy * ((1 - fx) * static_cast<double>(row1[0]) + fx * static_cast<double>(row1[1]));
}

// The median of values[first, end), through scratch.
double median_of(const std::vector<double>& values, std::size_t first,
                 std::vector<double>& scratch) {
  if (first >= values.size()) return 0.0;
  scratch.assign(values.begin() + static_cast<std::ptrdiff_t>(first), values.end());
  const auto middle = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), middle, scratch.end());
  return *middle;
}

cv::Point2d unit(const cv::Point2d& v) {
  const double length = std::hypot(v.x, v.y);
  return length > 0.0 ? v / length : cv::Point2d(0, 0);
}

// The unit direction `from` turned toward unit `to` by at most max_turn_rad
// (all the way where max_turn_rad is not positive).
cv::Point2d turn_toward(const cv::Point2d& from, const cv::Point2d& to, double max_turn_rad) {
  if (!(max_turn_rad > 0.0)) return to;
  const double turn = std::atan2(from.x * to.y - from.y * to.x, from.dot(to));
  if (std::abs(turn) <= max_turn_rad) return to;
  const double angle = std::copysign(max_turn_rad, turn);
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * from.x - s * from.y, s * from.x + c * from.y};
}

// The direction from the entry whose ray holds the highest median crest.
// A ray is given up once more than half its samples lie below
// min_ridge_grey or at most the best median so far: its median then could
// neither start a trace nor beat the best, so the answer is the same as
// with every ray measured whole (trace_ridge needs best_median only where
// it is at least min_ridge_grey).
cv::Point2d best_direction(const cv::Mat& grey, const cv::Point2d& entry,
                           const RidgeSettings& settings, std::vector<double>& heights,
                           std::vector<double>& scratch, double& best_median) {
  cv::Point2d best{0, 0};
  best_median = 0.0;
  const cv::Point2d expected = settings.expected_direction;
  const bool restricted = expected != cv::Point2d(0, 0) && settings.max_start_turn_deg < 180.0;
  const double min_cosine =
      restricted ? std::cos(settings.max_start_turn_deg * std::numbers::pi / 180.0) : -2.0;
  const double first_r = settings.start_radius_px;
  const double last_r = settings.start_radius_px + settings.probe_length_px;
  std::size_t samples_per_ray = 0;
  for (double r = first_r; r <= last_r; r += settings.start_probe_step_px) ++samples_per_ray;
  // The median is the sorted heights' element size / 2 (size at most
  // samples_per_ray): it is hopeless once this many are.
  const std::size_t hopeless_count = samples_per_ray / 2 + 1;
  for (double angle_deg = 0.0; angle_deg < 360.0; angle_deg += kDirectionStepDeg) {
    const double angle = angle_deg * std::numbers::pi / 180.0;
    const cv::Point2d d{std::cos(angle), std::sin(angle)};
    if (d.dot(expected) < min_cosine) continue;
    heights.clear();
    const double floor_grey = settings.min_ridge_grey;
    const double bar = best_median;
    std::size_t hopeless = 0;
    for (double r = first_r; r <= last_r && hopeless < hopeless_count;
         r += settings.start_probe_step_px) {
      const cv::Point2d p = entry + r * d;
      if (!inside(grey, p, 1.0)) continue;
      double height = ridge_height(grey, p, d, settings.side_offset_px);
      // Either side at the reach only: the crest of a thin jet is as wide.
      if (const double c = settings.start_cross_reach_px; c > 0.0) {
        const cv::Point2d n{-d.y, d.x};
        height = std::max({height, ridge_height(grey, p + c * n, d, settings.side_offset_px),
                           ridge_height(grey, p - c * n, d, settings.side_offset_px)});
      }
      if (height < floor_grey || height <= bar) ++hopeless;
      heights.push_back(height);
    }
    if (hopeless >= hopeless_count) continue;
    // A ray that leaves the frame at once says nothing.
    if (static_cast<double>(heights.size()) * settings.start_probe_step_px <
        0.5 * settings.probe_length_px)
      continue;
    const double median = median_of(heights, 0, scratch);
    if (median > best_median) {
      best_median = median;
      best = d;
    }
  }
  return best;
}

}  // namespace

namespace {

// The crest over its sides at p across d, three samples along d, each
// sample taken by sample_at.
template <typename Sampler>
double crest_over_sides(const cv::Point2d& p, const cv::Point2d& d, double side_offset_px,
                        Sampler sample_at) {
  const cv::Point2d n{-d.y, d.x};
  double centre = 0.0;
  double left = 0.0;
  double right = 0.0;
  for (int k = -1; k <= 1; ++k) {
    const cv::Point2d q = p + static_cast<double>(k) * d;
    centre += sample_at(q);
    left += sample_at(q + side_offset_px * n);
    right += sample_at(q - side_offset_px * n);
  }
  return (centre - std::max(left, right)) / 3.0;
}

}  // namespace

double ridge_height(const cv::Mat& grey, const cv::Point2d& p, const cv::Point2d& d,
                    double side_offset_px) {
  // Every sample lies within these of p along x and y.
  const double side = std::abs(side_offset_px);
  const double reach_x = std::abs(d.x) + side * std::abs(d.y);
  const double reach_y = std::abs(d.y) + side * std::abs(d.x);
  if (p.x - reach_x >= 0.0 && p.y - reach_y >= 0.0 && p.x + reach_x < grey.cols - 1.0 &&
      p.y + reach_y < grey.rows - 1.0) {
    return crest_over_sides(p, d, side_offset_px,
                            [&](const cv::Point2d& q) { return sample_inside(grey, q); });
  }
  return crest_over_sides(p, d, side_offset_px,
                          [&](const cv::Point2d& q) { return sample(grey, q); });
}

void trace_ridge(const cv::Mat& grey, const cv::Point2d& entry_px, const RidgeSettings& settings,
                 RidgeTrace& trace) {
  trace.found = false;
  trace.points.clear();
  trace.end_px = entry_px;
  trace.end_direction = {0, 0};
  trace.left_frame = false;
  trace.median_ridge_grey = 0.0;
  trace.length_px = 0.0;
  std::vector<double>& heights = trace.heights;
  heights.clear();
  if (grey.empty() || grey.type() != CV_8UC1 || grey.cols < 4 || grey.rows < 4) return;
  double start_median = 0.0;
  cv::Point2d d = best_direction(grey, entry_px, settings, heights, trace.scratch, start_median);
  heights.clear();
  if (start_median < settings.min_ridge_grey) return;

  cv::Point2d p = entry_px;
  trace.points.push_back(entry_px);
  double gap_px = 0.0;
  const double max_turn_rad = settings.max_turn_deg_per_step * std::numbers::pi / 180.0;
  // Where the turn is limited, the crest is searched across the line the
  // trace's direction draws, not about the last crest: else a stripe of the
  // ground crossing at a slant pulls the crest along it up to
  // max_cross_shift_px a step, whatever the direction does.
  const bool along_line = max_turn_rad > 0.0;
  cv::Point2d line_point = p;
  const double max_steps = 2.0 * (grey.cols + grey.rows);
  for (int step = 0; step < max_steps; ++step) {
    const cv::Point2d ahead = (along_line ? line_point : p) + d;
    line_point = ahead;
    if (!inside(grey, ahead, 0.0)) {
      // The crest was still there on the last step: the jet goes on out of view.
      trace.left_frame = gap_px == 0.0;
      break;
    }
    const cv::Point2d n{-d.y, d.x};
    double best_height = -1e9;
    cv::Point2d best_point = ahead;
    for (double c = -settings.max_cross_shift_px; c <= settings.max_cross_shift_px;
         c += kCrossStepPx) {
      const cv::Point2d q = ahead + c * n;
      const double height = ridge_height(grey, q, d, settings.side_offset_px);
      // Ties keep the point nearest the predicted one.
      if (height > best_height + 1e-9 ||
          (std::abs(height - best_height) <= 1e-9 && std::abs(c) < cv::norm(best_point - ahead))) {
        best_height = height;
        best_point = q;
      }
    }
    const double running =
        heights.empty()
            ? start_median
            : median_of(heights, heights.size() - std::min(heights.size(), kRunningPoints),
                        trace.scratch);
    const double threshold = std::max(settings.min_ridge_grey, settings.ridge_share * running);
    if (best_height >= threshold) {
      p = best_point;
      heights.push_back(best_height);
      trace.points.push_back(p);
      gap_px = 0.0;
      if (trace.points.size() > kDirectionChordPoints) {
        const cv::Point2d chord =
            unit(p - trace.points[trace.points.size() - 1 - kDirectionChordPoints]);
        if (chord != cv::Point2d(0, 0)) d = turn_toward(d, chord, max_turn_rad);
      }
    } else {
      p = ahead;
      gap_px += 1.0;
      const double max_gap_px = heights.empty() && settings.max_first_gap_px > 0.0
                                    ? settings.max_first_gap_px
                                    : settings.max_gap_px;
      if (gap_px > max_gap_px) break;
    }
  }
  trace.end_px = trace.points.back();
  trace.end_direction = d;
  trace.median_ridge_grey = median_of(heights, 0, trace.scratch);
  trace.length_px = cv::norm(trace.end_px - entry_px);
  trace.found = trace.length_px >= settings.min_length_px;
}

}  // namespace firetrack::vision::detail
