#include "landing_line.hpp"

#include <algorithm>
#include <cmath>

namespace firetrack::vision::detail {

namespace {

// Fewer trace points than this make no line.
constexpr std::size_t kMinTracePoints = 8;

}  // namespace

bool fit_trace_line(const std::vector<cv::Point2d>& points, std::size_t count, bool by_rows,
                    double& a0, double& a1) {
  if (count < kMinTracePoints) return false;
  double n = 0.0, sum_s = 0.0, sum_c = 0.0, sum_ss = 0.0, sum_sc = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double s = by_rows ? points[i].y : points[i].x;
    const double c = by_rows ? points[i].x : points[i].y;
    n += 1.0;
    sum_s += s;
    sum_c += c;
    sum_ss += s * s;
    sum_sc += s * c;
  }
  const double determinant = n * sum_ss - sum_s * sum_s;
  if (std::abs(determinant) < 1e-9) return false;
  a0 = (sum_ss * sum_c - sum_s * sum_sc) / determinant;
  a1 = (n * sum_sc - sum_s * sum_c) / determinant;
  return true;
}

cv::Point2d line_direction(const TracePlan& plan, double a1) {
  return plan.by_rows ? cv::Point2d(a1, 1.0) * plan.step : cv::Point2d(1.0, a1) * plan.step;
}

CoherentJet measure_coherent_jet(TraceBuffers& buffers, std::size_t count, double a1,
                                 double width_quantile) {
  std::vector<double>& sorted = buffers.sorted;
  const auto end = static_cast<std::ptrdiff_t>(count);
  sorted.assign(buffers.water_width_px.begin(), buffers.water_width_px.begin() + end);
  const double quantile = std::clamp(width_quantile, 0.0, 1.0);
  auto median_width = sorted.begin() + static_cast<std::ptrdiff_t>(
                                           quantile * static_cast<double>(sorted.size() - 1) + 0.5);
  std::nth_element(sorted.begin(), median_width, sorted.end());
  CoherentJet jet;
  jet.width_px = std::max(1.5, *median_width / std::sqrt(1.0 + a1 * a1));
  sorted.clear();
  for (std::size_t i = 0; i < count; ++i) {
    sorted.push_back(buffers.peak_grey[i] - buffers.ground_grey[i]);
  }
  auto median_contrast = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), median_contrast, sorted.end());
  jet.contrast_grey = *median_contrast;
  return jet;
}

}  // namespace firetrack::vision::detail
