#pragma once
// The water jet and its landing point in a visible frame (filter out),
// following the paper's §4: grey value D (eq 10), binarisation, removal of
// impurity points, rejection of disturbing regions by the jet's character,
// the per-step maximum-grey point M_i searched in a window around the
// previous one, the end test T1 against Td (eq 11, 12), the least-squares
// line (eq 13) and the landing point by eq 14.

#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/vision/frame_quality.hpp"

namespace firetrack::vision {

struct LandingDetectorParams {
  // Binarisation, on a copy reduced by `reduction`: median + sigmas * robust
  // sigma, at least min_contrast_grey above the median.
  int reduction = 2;
  double threshold_sigmas = 3.0;
  double min_contrast_grey = 35.0;
  // The jet region: the component that starts within nozzle_search_fraction
  // of the image diagonal from the nozzle, at least min_length_fraction of
  // the diagonal long and elongated (length over mean width).
  double nozzle_search_fraction = 0.04;
  double min_length_fraction = 0.05;
  double min_elongation = 4.0;
  // The trace: the paper's window X(i, b-5) .. X(i, b+5) around the
  // previous point, as a half-width in pixels at 720 rows (scaled).
  int window_half_width_px_at_720p = 9;
  // Grey and colour are averaged over this many pixels along the trace
  // (odd), so that gaps between droplets do not end it.
  int along_average_px = 5;
  // Eq 12's step: compare M_i with M_(i+3).
  int end_test_step = 3;
  // Td: the coherent jet ends where T1 reaches it.
  double end_threshold = 70.0;
  // Consecutive steps T1 must stay at or above Td to end the coherent jet.
  int end_confirm_steps = 2;
  // Water: at least this many grey levels above the local ground (the
  // median across the search band), and not fire-coloured (red at most
  // max_red_over_blue above blue).
  double water_contrast_grey = 30.0;
  double max_red_over_blue = 30.0;
  // Across the trace, the band searched for water is this share of the
  // image diagonal either side; the trace gives up after this share of the
  // scan without water (the jet has ended and only ground follows).
  double band_half_width_fraction = 0.05;
  double max_gap_fraction = 0.04;
  // The splash is where the water, beyond the coherent jet, is widest, if
  // that is at least splash_width_factor times the coherent jet's width
  // (and at least min_splash_width_px_at_720p).
  double splash_width_factor = 1.5;
  double min_splash_width_px_at_720p = 10.0;
  FrameQualityLimits quality{250, 0.30, 25, 0.20};
};

struct JetDetection {
  FrameVerdict verdict = FrameVerdict::invalid;
  bool found = false;
  cv::Point2d landing_px;
  // Eq 13's line, cross = a0 + a1 * scan, in the scan's coordinates: for a
  // jet scanned by rows scan is v and cross is u (the paper's form with its
  // axes named by the scan); for one scanned by columns the reverse.
  double a0 = 0.0;
  double a1 = 0.0;
  bool scanned_by_rows = true;
  std::vector<cv::Point2d> points;  // the M_i of the coherent jet, nozzle first
  cv::Point2d splash_centre_px;
  double splash_radius_px = 0.0;
  double confidence = 0.0;
};

// Grey and colour of a small patch around a trace point.
struct PatchColour {
  double grey = 0.0;  // D of eq 10
  double blue = 0.0;
  double green = 0.0;
  double red = 0.0;
};

class LandingPointDetector {
 public:
  explicit LandingPointDetector(const LandingDetectorParams& params = {});

  // frame: CV_8UC3 (BGR); a grey frame works without the colour term.
  // nozzle_px: where the jet enters the image, from the camera's mounting.
  void detect(const cv::Mat& frame, const cv::Point2d& nozzle_px, JetDetection& detection);

  const LandingDetectorParams& params() const { return params_; }

 private:
  LandingDetectorParams params_;
  cv::Mat grey_;
  cv::Mat reduced_;
  cv::Mat binary_;
  cv::Mat labels_;
  cv::Mat stats_;
  cv::Mat centroids_;
  GreyStatistics statistics_;
  std::vector<PatchColour> trace_colours_;
  std::vector<double> water_width_px_;  // per trace step
  std::vector<double> water_cross_px_;  // per trace step: centre of the water across
  std::vector<double> water_ground_;    // per trace step: the local ground's grey
  std::vector<double> band_values_;
  std::vector<double> band_sorted_;
};

}  // namespace firetrack::vision
