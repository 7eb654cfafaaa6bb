#pragma once
// The jet's region in the reduced frame (the paper's §4, Fig 8): the frame
// binarised, its connected regions labelled, and the disturbing ones (a
// fire, a sunlit puddle) rejected by the jet's character. Internal to the
// landing detector.

#include <opencv2/core.hpp>

#include "firetrack/vision/frame_quality.hpp"
#include "firetrack/vision/landing_detector.hpp"

namespace firetrack::vision::detail {

// OpenCV's outputs, kept between frames.
struct RegionBuffers {
  cv::Mat binary;
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  int label_count = 0;
};

// Binarisation of the reduced copy at median + max(min_contrast_grey,
// threshold_sigmas * robust sigma), and its 8-connected regions. Impurity
// points are left to the region filters: a morphological opening would
// also erase a thin jet (4 px at full resolution is 2 px at half size).
void label_bright_regions(const cv::Mat& reduced, const GreyStatistics& statistics,
                          const LandingDetectorParams& params, RegionBuffers& regions);

// Which regions may be the jet's.
enum class JetRegionKind {
  // Long and elongated: a jet by its shape alone.
  long_jet,
  // Any region that starts at the nozzle, however short: a near jet whose
  // splash lies a few tens of pixels from the nozzle (its water and splash
  // one blob). Only a landing whose splash passes its checks may stand on it.
  short_jet,
};

// Rejection of disturbing regions: the jet starts at the nozzle, is long
// and elongated (long_jet); a fire or a sunlit puddle is not. Of the
// regions that pass, the largest. nozzle_px and centroid_px at full
// resolution, scale full-resolution pixels per reduced pixel. False where
// none passes.
bool find_jet_region(const RegionBuffers& regions, const cv::Point2d& nozzle_px, double scale,
                     double diagonal_px, const LandingDetectorParams& params, JetRegionKind kind,
                     cv::Point2d& centroid_px);

}  // namespace firetrack::vision::detail
