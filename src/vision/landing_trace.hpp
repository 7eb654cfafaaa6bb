#pragma once
// The trace of the coherent jet (the paper's §4, Fig 9): from the nozzle,
// one row or column a step, the point of maximum grey M_i in a window
// about the previous one; beside it, across a band, the local ground and
// how wide the water is; and the end test T1 against Td (eq 10 to 12).
// Internal to the landing detector.

#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

#include "firetrack/vision/landing_detector.hpp"

namespace firetrack::vision::detail {

// How the trace runs over one frame, in the scan's coordinates: scan along
// the trace (rows or columns), cross across it.
struct TracePlan {
  bool by_rows = true;      // rows where the jet runs closer to vertical, else columns
  int step = 1;             // +1 or -1 along the scan, away from the nozzle
  int scan_size = 0;        // rows when by rows, else columns
  int cross_size = 0;       // the other
  int half_window = 2;      // M_i's window, either side of the previous point
  int band_half_width = 4;  // the band across, for the ground and the water's width
  int max_gap_steps = 3;    // steps without water that end the trace
  int along = 1;            // grey and colour averaged over this many pixels along (odd)
  int start_scan = 0;       // the nozzle's position, clipped to the frame
  double start_cross = 0.0;
};

// The scan's direction from the nozzle toward the jet region's centroid.
TracePlan plan_trace(const cv::Point2d& nozzle_px, const cv::Point2d& centroid_px,
                     cv::Size frame_size, int half_window, int band_half_width,
                     const LandingDetectorParams& params);

// Image coordinates of a trace position given as (scan, cross).
inline cv::Point to_image(bool by_rows, int scan, int cross) {
  return by_rows ? cv::Point(cross, scan) : cv::Point(scan, cross);
}

// Eq 10 over a patch: the mean colour over `along` pixels along the scan
// and 3 across (clipped to the image), and its grey value D.
PatchColour patch_colour(const cv::Mat& frame, bool by_rows, int scan, int cross, int along);

// Eq 11: the chromatic aberration C between two points.
double chromatic_aberration(const PatchColour& m, const PatchColour& n);

// Eq 12: T1 = |D(later) - D(earlier)| + C(later - earlier), for M_(i+k)
// and M_i.
double termination_t1(const PatchColour& later, const PatchColour& earlier);

// The trace's record and scratch, kept between frames.
struct TraceBuffers {
  std::vector<double> window_grey;     // M_i's window, 2 half widths + 1 (sized per frame size)
  std::vector<PatchColour> colours;    // per step: eq 10's patch at M_i
  std::vector<double> water_width_px;  // per step: the water's width across the band
  std::vector<double> peak_grey;       // per step: the grey at M_i
  std::vector<double> ground_grey;     // per step: the local ground's grey
  std::vector<double> band_grey;       // scratch: the band's grey at this step
  std::vector<double> sorted;          // scratch: for medians
};

// M_i at one step: its position across, and the (along-averaged) grey there.
struct TracePoint {
  double cross = 0.0;
  double peak_grey = 0.0;
};

// M_i: in the window of plan.half_window either side of the previous
// point, the point of maximum grey averaged along the scan (so that a gap
// between droplets does not lose the trace); for a flat-topped (saturated)
// jet, the middle of the run of near-maximal values. window_grey holds at
// least the window's width.
TracePoint maximum_grey_point(const cv::Mat& grey, const TracePlan& plan, int scan,
                              double previous_cross, std::vector<double>& window_grey);

// Across the trace at one step: the band's grey, plan.band_half_width
// either side of `centre` (clipped to the frame), into band_grey; returns
// the band's first position across.
int sample_band(const cv::Mat& grey, const TracePlan& plan, int scan, int centre,
                std::vector<double>& band_grey);

// The local ground: the band's median grey.
double local_ground(const std::vector<double>& band_grey, std::vector<double>& sorted);

// How wide the water is across the band: pixels at least
// water_contrast_grey above the ground that are not fire-coloured (red at
// most max_red_over_blue above blue).
double water_width(const cv::Mat& frame, const TracePlan& plan, int scan, int band_low,
                   const std::vector<double>& band_grey, double ground,
                   const LandingDetectorParams& params);

// Eq 12's termination: the coherent jet ends where T1 between M_i and
// M_(i+k) reaches Td on end_confirm_steps tests in a row.
class CoherentEndTest {
 public:
  explicit CoherentEndTest(const LandingDetectorParams& params);

  // Tests the step just traced (colours[step_index]); true once ended.
  bool ends_at(const std::vector<PatchColour>& colours, int step_index);

  // Once ended at step_index: the coherent jet's last step. The change
  // lies between M_i and M_(i+k) of the first test above Td.
  std::size_t last_coherent_step(int step_index) const;

 private:
  double threshold_;
  int step_;
  int confirm_steps_;
  int above_ = 0;
};

// The share of the first `count` steps whose patch (eq 10) is
// fire-coloured: red more than max_red_over_blue above blue.
double fire_coloured_share(const std::vector<PatchColour>& colours, std::size_t count,
                           double max_red_over_blue);

// The trace from the nozzle: M_i into points, one a step, and the per-step
// record into buffers, until eq 12's termination, plan.max_gap_steps
// without water, or the frame's edge. Returns the coherent jet's last
// point (at most the last with water).
std::size_t trace_coherent_jet(const cv::Mat& frame, const cv::Mat& grey, const TracePlan& plan,
                               const LandingDetectorParams& params, TraceBuffers& buffers,
                               std::vector<cv::Point2d>& points);

}  // namespace firetrack::vision::detail
