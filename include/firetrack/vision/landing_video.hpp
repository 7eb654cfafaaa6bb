#pragma once
// The water jet and its landing point over a video (issue 18.1): the
// change against a water-off reference (the first frames, before the
// valve opens, their per-pixel median), the trace along the jet's own
// direction over that change from the nozzle, the splash found in the
// change at the trace's end and beyond its gaps, and the landing point as
// a robust estimate over a window of frames with its spread. Whatever the
// water looks like, it is what changed. The view must stay still (or be
// compensated) between the reference and the frames judged.

#include <cstddef>
#include <deque>
#include <opencv2/core.hpp>
#include <vector>

namespace firetrack::vision {

struct VideoLandingParams {
  // Frames averaged (per-pixel median) into the water-off reference.
  int reference_frames = 10;
  // The trace's crest on the change image: at least this many grey levels
  // of change above both sides (and 0.3 of the trace's running median).
  double min_change_grey = 12.0;
  // Change pixels: at least this many grey levels, and the change image's
  // median + change_sigmas robust sigmas (the reference's own noise).
  double min_splash_change_grey = 10.0;
  double change_sigmas = 4.0;
  // The splash is searched within this radius (at 720 rows, scaled) of its
  // seed, beyond the trace's end; fewer than min_splash_pixels change
  // pixels there and the trace's end is the landing point.
  double splash_radius_px_at_720p = 48.0;
  int min_splash_pixels = 12;
  // The robust landing point: the median of the landings found in the last
  // window_frames frames, its spread the median distance from it.
  int window_frames = 9;
  // Only landings with a splash found in the change count (the controller's
  // setting); otherwise the water's far end counts where no splash is.
  bool require_splash = false;
  // Within the splash's search region, fire-coloured pixels of a BGR frame
  // (red more than this above blue) are not change: flames flicker where
  // the water lands. 0 turns it off.
  double max_red_over_blue = 30.0;
};

struct VideoLanding {
  bool reference = false;  // this frame went into the reference (nothing judged)
  bool jet_found = false;  // a trace from the nozzle over the change
  bool landing_in_view = false;
  bool landing_out_of_view = false;  // the jet leaves the frame's edge: a jet with no landing
  cv::Point2d landing_px;            // this frame's, with landing_in_view
  cv::Point2d exit_px;               // where it leaves, with landing_out_of_view
  double splash_radius_px = 0.0;     // of the change pixels found about the landing
  bool splash_found = false;         // a splash in the change at the water's far end
  std::vector<cv::Point2d> points;   // the trace, nozzle first
  // Over the last window_frames frames (this one included): the median of
  // the landings found, how many there were and their spread (the median
  // distance from that median).
  bool window_found = false;
  cv::Point2d window_landing_px;
  double window_spread_px = 0.0;
  int window_landings = 0;
};

// Where the change is looked for, for a caller that knows roughly where
// its water goes: the box about the nozzle's pixel and the landings it
// expects (the jet model's, the last found), widened on every side by
// margin_share of the frame's height (a jet model's error, the splash and
// its search about the water's far end), within the frame. With nothing
// expected, the whole frame.
cv::Rect landing_search_region(cv::Size frame_size, const cv::Point2d& nozzle_px,
                               const std::vector<cv::Point2d>& expected_landings_px,
                               double margin_share = 0.25);

class VideoLandingDetector {
 public:
  VideoLandingDetector(const VideoLandingParams& params, const cv::Point2d& nozzle_px);

  // frame: CV_8UC1 or CV_8UC3, every frame the same size (else
  // std::invalid_argument). The first reference_frames frames build the
  // reference.
  void process(const cv::Mat& frame, VideoLanding& landing);

  // One frame against a reference the caller keeps (the controller's
  // WaterOffReference, turned to the frame's view): uncovered (CV_8UC1,
  // 255 where the reference does not see, or empty) is no change; the
  // nozzle is this frame's. The window goes on from the last frame judged.
  // `region` (empty: the whole frame) bounds where change is looked for:
  // the water's path and its splash, as the caller predicts them; the
  // reference need be valid only there.
  void process_against(const cv::Mat& frame, const cv::Mat& reference, const cv::Mat& uncovered,
                       const cv::Point2d& nozzle_px, VideoLanding& landing,
                       const cv::Rect& region = {});
  // The window starts afresh (the aim moved: the landing moves).
  void restart_window();

  const cv::Mat& reference() const { return reference_; }

 private:
  void build_reference();
  void judge(const cv::Mat& frame, const cv::Mat& grey, const cv::Mat& reference,
             const cv::Mat& uncovered, const cv::Point2d& nozzle_px, const cv::Rect& region,
             VideoLanding& landing);
  void update_window(const VideoLanding& landing, VideoLanding& out);

  VideoLandingParams params_;
  cv::Point2d nozzle_px_;
  std::vector<cv::Mat> reference_frames_;
  cv::Mat reference_;
  cv::Mat grey_;
  cv::Mat change_;
  cv::Mat raw_change_;
  cv::Mat splash_mask_;
  cv::Mat fire_mask_;
  std::deque<bool> window_found_;
  std::deque<cv::Point2d> window_points_;
};

}  // namespace firetrack::vision
