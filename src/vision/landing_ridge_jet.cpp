#include "landing_ridge_jet.hpp"

#include <algorithm>
#include <cmath>

namespace firetrack::vision::detail {

namespace {

// The jet's crest lies within this of a trace point (the trace moves its
// crest up to 3 px across a step at 720 rows).
constexpr int kPeakReachPx = 3;
constexpr std::size_t kMinMeasuredPoints = 8;

double median_of(std::vector<double>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

bool measure_ridge_jet(const cv::Mat& grey, const std::vector<cv::Point2d>& points,
                       const JetPath& path, int band_half_width, double water_contrast_grey,
                       RidgeJetBuffers& buffers, CoherentJet& jet) {
  std::vector<double>& band = buffers.band;
  buffers.widths.clear();
  buffers.contrasts.clear();
  const int half = std::max(kPeakReachPx + 1, band_half_width);
  for (std::size_t i = 1; i < points.size(); i += 2) {
    const cv::Point2d& p = points[i];
    const cv::Point2d across = path.across(path.along_of(p));
    // The band across p, cut where it leaves the frame.
    band.clear();
    int centre = -1;
    for (int k = -half; k <= half; ++k) {
      const cv::Point2d q = p + static_cast<double>(k) * across;
      const int x = static_cast<int>(std::lround(q.x));
      const int y = static_cast<int>(std::lround(q.y));
      if (x < 0 || y < 0 || x >= grey.cols || y >= grey.rows) {
        if (k > 0) break;
        band.clear();
        continue;
      }
      if (k == 0) centre = static_cast<int>(band.size());
      band.push_back(grey.at<uchar>(y, x));
    }
    const int size = static_cast<int>(band.size());
    if (centre < 0 || size < 2 * kPeakReachPx + 1) continue;
    int peak = centre;
    for (int k = std::max(0, centre - kPeakReachPx); k <= std::min(size - 1, centre + kPeakReachPx);
         ++k) {
      if (band[static_cast<std::size_t>(k)] > band[static_cast<std::size_t>(peak)]) peak = k;
    }
    const double peak_grey = band[static_cast<std::size_t>(peak)];
    // The ground: the band's median (the jet covers little of it).
    buffers.sorted.assign(band.begin(), band.end());
    const double ground = median_of(buffers.sorted);
    const double water = ground + water_contrast_grey;
    if (peak_grey < water) continue;
    int low = peak;
    int high = peak;
    while (low > 0 && band[static_cast<std::size_t>(low - 1)] >= water) --low;
    while (high + 1 < size && band[static_cast<std::size_t>(high + 1)] >= water) ++high;
    buffers.widths.push_back(static_cast<double>(high - low + 1));
    buffers.contrasts.push_back(peak_grey - ground);
  }
  if (buffers.widths.size() < kMinMeasuredPoints) return false;
  jet.width_px = std::max(1.5, median_of(buffers.widths));
  jet.contrast_grey = median_of(buffers.contrasts);
  return true;
}

}  // namespace firetrack::vision::detail
