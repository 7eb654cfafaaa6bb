#pragma once
// A trace along the jet's own direction (issue 18.1): from the jet's
// expected entry, the direction in which a bright ridge runs (brighter than
// the image on both sides of it), then one step at a time along that
// direction, the ridge's crest searched across it, the direction following
// the trace as the jet bows. No row or column is preferred, so a jet at any
// angle, and one that leaves the frame's edge, is followed alike. It runs on
// grey frames (the jet brighter than what is around it) and on change
// images against a water-off reference (the jet is what changed). Internal
// to the vision library.

#include <opencv2/core.hpp>
#include <vector>

namespace firetrack::vision::detail {

struct RidgeSettings {
  double side_offset_px = 6.0;      // where the image beside the crest is sampled, either side
  double max_cross_shift_px = 2.0;  // how far across the crest may move in one step
  double min_ridge_grey = 8.0;      // the crest at least this far above both sides
  double ridge_share = 0.3;         // and this share of the trace's running median crest
  double max_gap_px = 12.0;         // along the direction without a crest ends the trace
  // Before the first crest point, at most this far along the direction
  // chosen (0: max_gap_px). The direction's ray holds the crest, but the
  // jet's start may not show on it: against the sky, or in haze.
  double max_first_gap_px = 0.0;
  double start_radius_px = 4.0;   // the direction search starts this far from the entry
  double probe_length_px = 40.0;  // and runs this far along each direction
  double min_length_px = 20.0;    // a shorter trace is no jet
  // Where given (non-zero, unit), the start's direction is searched only
  // within max_start_turn_deg of it: a trace started on the jet away from
  // the nozzle runs on away from it.
  cv::Point2d expected_direction{0, 0};
  double max_start_turn_deg = 180.0;
  // The start's direction search takes the highest crest of each point on
  // its ray and the two this far either side of it (0: on the ray alone):
  // a thin jet a pixel or two wide is missed by a ray a degree off it.
  double start_cross_reach_px = 0.0;
  double start_probe_step_px = 1.0;  // the direction search's samples this far apart on a ray
  // The trace's direction turns by at most this much a step (0: as the
  // chord over its last crest points turns), and the crest is then searched
  // across the line that direction draws rather than about the last crest.
  // A jet's image bows slowly; where it breaks into droplets the crest
  // jumps from one to the next and the chord can swing onto a stripe of the
  // ground beside it.
  double max_turn_deg_per_step = 0.0;
};

struct RidgeTrace {
  bool found = false;  // a ridge at least min_length_px long from the entry
  std::vector<cv::Point2d> points;
  cv::Point2d end_px;               // the last crest point (the water's end when not left_frame)
  cv::Point2d end_direction{0, 0};  // the unit direction there
  bool left_frame = false;          // the trace reached the frame's edge with the crest still on
  double median_ridge_grey = 0.0;   // the crest's median height over the trace
  double length_px = 0.0;
  // Scratch, kept between calls so that a steady stream of frames does not
  // allocate: the crest's heights, and a copy for medians.
  std::vector<double> heights;
  std::vector<double> scratch;
};

// The crest's height at p for unit direction d: the mean grey over three
// samples along d minus the brighter of the two sides at side_offset_px.
double ridge_height(const cv::Mat& grey, const cv::Point2d& p, const cv::Point2d& d,
                    double side_offset_px);

// grey: CV_8UC1. entry_px: where the jet enters the image (the nozzle).
// trace's buffers are reused.
void trace_ridge(const cv::Mat& grey, const cv::Point2d& entry_px, const RidgeSettings& settings,
                 RidgeTrace& trace);

}  // namespace firetrack::vision::detail
