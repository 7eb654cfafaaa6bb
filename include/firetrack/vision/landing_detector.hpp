#pragma once
// The water jet and its landing point in a visible frame (filter out),
// following the paper's §4: grey value D (eq 10), binarisation, removal of
// impurity points, rejection of disturbing regions by the jet's character,
// the per-step maximum-grey point M_i searched in a window around the
// previous one, the end test T1 against Td (eq 11, 12), the least-squares
// line (eq 13) and the landing point by eq 14. Beyond the coherent jet the
// detector walks along the jet's predicted path through the droplets to
// the splash, and reports a landing point only where a splash at the end of
// the water passes its checks (docs/vision.md).

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/vision/frame_quality.hpp"

namespace firetrack::vision::detail {
// The detector's buffers, kept between frames (src/vision/landing_workspace.hpp).
struct LandingWorkspace;
}  // namespace firetrack::vision::detail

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
  // Beyond the coherent jet, the walk along its path predicted from the
  // trace (a parabola about eq 13's line). A droplet is at least
  // droplet_contrast_share of the jet's own contrast over the ground, at
  // least droplet_ground_sigmas robust sigmas of the ground's texture, and
  // at least water_contrast_grey. The corridor searched across the path
  // starts at the jet's width and widens by corridor_growth per pixel
  // walked, to at most corridor_max_jet_widths jet widths either side.
  // walk_gap_jet_widths jet widths (at least walk_gap_px_at_720p) without
  // water end the walk.
  double droplet_contrast_share = 0.5;
  double droplet_ground_sigmas = 4.5;
  double corridor_growth = 0.1;
  double corridor_max_jet_widths = 3.0;
  double walk_gap_jet_widths = 5.0;
  double walk_gap_px_at_720p = 16.0;
  // The splash: its diameter at least splash_width_factor times the jet's
  // width and at least min_splash_width_px_at_720p; its radius at most
  // max_splash_radius_px_at_720p (larger splashes are not reported).
  double splash_width_factor = 1.5;
  double min_splash_width_px_at_720p = 10.0;
  double max_splash_radius_px_at_720p = 48.0;
  // Mist and spray cover it: the mean contrast over its disc (clear of the
  // arriving stream) at least min_splash_contrast_grey above the ground's
  // median plus 10, at least min_splash_coverage of the disc above that,
  // and the mean at most max_splash_jet_contrast of the coherent jet's own
  // contrast. Where a real jet strikes the ground its water is broken into
  // aerated whitewater, which scatters light as the stream does or more,
  // so a splash may be as bright as the jet; a white shirt, a car's paint
  // or glare is often brighter, and is still refused.
  double min_splash_contrast_grey = 12.0;
  double min_splash_coverage = 0.4;
  double max_splash_jet_contrast = 1.0;
  // The stream arriving in it: between min_stream_share (the jet's water
  // reaches it) and max_stream_share (it holds far more water than the
  // stream) of the water within its disc.
  double min_stream_share = 0.02;
  double max_stream_share = 0.4;
  // A landing point is reported (found) only at or above this confidence:
  // 0.5 is every check passed at its limit, above it with a margin. Values
  // below 0.5 are raised to it.
  double min_confidence = 0.5;
  // Where no jet region starts at the nozzle (a white jet against white
  // smoke joins it into one region): the trace along the jet's own
  // direction (landing_ridge.hpp), its crest at least this many grey levels
  // above both sides. It reports the jet and where its water ends, never a
  // found landing point: one image has no splash check it passed. 0 turns
  // it off.
  double direction_trace_min_ridge_grey = 20.0;
  FrameQualityLimits quality{250, 0.30, 25, 0.20};
};

// Why a landing point was, or was not, reported.
enum class LandingStatus : std::uint8_t {
  no_jet,             // the frame is unusable, no jet region at the nozzle, or too short a trace
  trace_lost,         // no splash located anywhere along the walk: the water was lost
  no_splash,          // splash candidates, but none passed its checks
  splash_left_frame,  // the water runs off the frame's edge before any splash passed
  ambiguous,          // a splash, but water goes on beyond it: something bright there
  landed,             // found: a splash at the end of the water passed every check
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
  // The M_i of the coherent jet, nozzle first, then the predicted path
  // every 4 px to the splash.
  std::vector<cv::Point2d> points;
  // The landing point is the splash's centre, moved half way across onto
  // the predicted path. When not found, landing_px and the splash hold the
  // best candidate's (for display only), or the water's end.
  cv::Point2d splash_centre_px;
  double splash_radius_px = 0.0;
  // The least of the splash checks' scores, each 1 when passed with a
  // comfortable margin, 0.5 exactly at its limit and 0 when failed by as
  // much again; 0 with no splash candidate. found is confidence >=
  // params.min_confidence.
  double confidence = 0.0;
  LandingStatus status = LandingStatus::no_jet;
  // The jet itself, apart from its landing (issue 18.1): traced from the
  // nozzle (by the region and trace above, or, where no jet region is
  // found, by the trace along the jet's own direction, landing_ridge.hpp).
  // A jet that runs off the frame's edge is a jet with its landing out of
  // view: landing_out_of_view, with exit_px where it leaves. found stays
  // the only landing point the controller may use.
  bool jet_found = false;
  bool landing_out_of_view = false;
  cv::Point2d exit_px;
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
  // frame_size: the frames' size where it is known (the camera's), so that
  // the buffers are sized here; without it, and for frames of another size,
  // the first frame of a size sizes them.
  explicit LandingPointDetector(const LandingDetectorParams& params = {}, cv::Size frame_size = {});
  // A copy has the same parameters and buffers of its own.
  LandingPointDetector(const LandingPointDetector& other);
  LandingPointDetector& operator=(const LandingPointDetector& other);
  ~LandingPointDetector();

  // frame: CV_8UC3 (BGR); a grey frame works without the colour term.
  // nozzle_px: where the jet enters the image, from the camera's mounting.
  void detect(const cv::Mat& frame, const cv::Point2d& nozzle_px, JetDetection& detection);

  const LandingDetectorParams& params() const { return params_; }

 private:
  // The region, trace, walk and splash search on a usable frame; with
  // short_jet, any region at the nozzle (a near jet), where only a landing
  // found stands.
  void detect_by_region(const cv::Mat& frame, const cv::Mat& grey, const cv::Point2d& nozzle_px,
                        double reduced_scale, bool short_jet, JetDetection& detection);

  LandingDetectorParams params_;
  std::unique_ptr<detail::LandingWorkspace> workspace_;
};

}  // namespace firetrack::vision
