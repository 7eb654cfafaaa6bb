#pragma once
// The jet's own width and contrast along a trace that followed its own
// direction (landing_ridge.hpp), measured as the region route measures its
// coherent jet (landing_line.hpp): so that the walk through the droplets
// and the splash checks can follow a jet the region search did not find.
// Internal to the landing detector.

#include <opencv2/core.hpp>
#include <vector>

#include "landing_line.hpp"
#include "landing_path.hpp"

namespace firetrack::vision::detail {

// At every other trace point past the entry, across the path: the local
// ground (the median over band_half_width px either side), the jet's
// contrast (the brightest grey within 3 px of the point over that ground)
// and its width (the run of pixels about that brightest one at least
// water_contrast_grey over the ground). Their medians over the points with
// water there; false where fewer than 8 points have. grey: CV_8UC1.
struct RidgeJetBuffers {
  std::vector<double> band;
  std::vector<double> sorted;
  std::vector<double> widths;
  std::vector<double> contrasts;
};
bool measure_ridge_jet(const cv::Mat& grey, const std::vector<cv::Point2d>& points,
                       const JetPath& path, int band_half_width, double water_contrast_grey,
                       RidgeJetBuffers& buffers, CoherentJet& jet);

}  // namespace firetrack::vision::detail
