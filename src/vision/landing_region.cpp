#include "landing_region.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace firetrack::vision::detail {

void label_bright_regions(const cv::Mat& reduced, const GreyStatistics& statistics,
                          const LandingDetectorParams& params, RegionBuffers& regions) {
  const double threshold =
      statistics.median +
      std::max(params.min_contrast_grey, params.threshold_sigmas * statistics.robust_sigma);
  cv::threshold(reduced, regions.binary, std::min(threshold, 254.0), 255, cv::THRESH_BINARY);
  regions.label_count = cv::connectedComponentsWithStats(
      regions.binary, regions.labels, regions.stats, regions.centroids, 8, CV_32S, cv::CCL_GRANA);
}

bool find_jet_region(const RegionBuffers& regions, const cv::Point2d& nozzle_px, double scale,
                     double diagonal_px, const LandingDetectorParams& params, JetRegionKind kind,
                     cv::Point2d& centroid_px) {
  const bool long_jet = kind == JetRegionKind::long_jet;
  const cv::Mat& stats = regions.stats;
  const cv::Point2d nozzle_reduced = nozzle_px * (1.0 / scale);
  int jet_label = -1;
  double jet_area = 0.0;
  for (int label = 1; label < regions.label_count; ++label) {
    const cv::Rect box(
        stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
        stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    const double area = stats.at<int>(label, cv::CC_STAT_AREA);
    const double gap_x = std::max({box.x - nozzle_reduced.x, 0.0, nozzle_reduced.x - box.br().x});
    const double gap_y = std::max({box.y - nozzle_reduced.y, 0.0, nozzle_reduced.y - box.br().y});
    if (std::hypot(gap_x, gap_y) * scale > params.nozzle_search_fraction * diagonal_px) continue;
    // Length: from the nozzle to the farthest corner of the region's box.
    double length = 0.0;
    for (const cv::Point2d corner :
         {cv::Point2d(box.x, box.y), cv::Point2d(box.br().x, box.y), cv::Point2d(box.x, box.br().y),
          cv::Point2d(box.br().x, box.br().y)}) {
      length = std::max(length, cv::norm(corner - nozzle_reduced));
    }
    if (long_jet && length * scale < params.min_length_fraction * diagonal_px) continue;
    if (long_jet && length * length / area < params.min_elongation) continue;
    if (area > jet_area) {
      jet_area = area;
      jet_label = label;
    }
  }
  if (jet_label < 0) return false;
  centroid_px = cv::Point2d(regions.centroids.at<double>(jet_label, 0) * scale,
                            regions.centroids.at<double>(jet_label, 1) * scale);
  return true;
}

}  // namespace firetrack::vision::detail
