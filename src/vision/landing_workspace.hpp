#pragma once
// The landing detector's workspace: every buffer its stages use, kept
// between frames and sized once for a frame size (at construction where
// the frame size is given, else by the first frame of a size), so that a
// steady stream of frames allocates nothing of the detector's own.
// Internal to the landing detector.

#include <cstddef>
#include <opencv2/core.hpp>

#include "firetrack/vision/frame_quality.hpp"
#include "firetrack/vision/landing_detector.hpp"
#include "landing_region.hpp"
#include "landing_ridge.hpp"
#include "landing_ridge_jet.hpp"
#include "landing_ridge_seeds.hpp"
#include "landing_splash.hpp"
#include "landing_trace.hpp"

namespace firetrack::vision::detail {

// What follows from the parameters and the frame's size alone.
struct FrameScales {
  cv::Size frame_size;      // what the rest was worked out for
  double rows_scale = 1.0;  // rows over 720: the parameters' _at_720p scale
  double diagonal_px = 0.0;
  int half_window = 2;      // M_i's window, either side of the previous point
  int band_half_width = 4;  // the trace's band across, either side
  double max_splash_radius_px = 1.0;
  std::size_t points_capacity = 0;  // JetDetection::points at most
};

struct LandingWorkspace {
  cv::Mat grey;
  cv::Mat reduced;
  GreyStatistics statistics;
  RegionBuffers regions;
  TraceBuffers trace;
  WalkBuffers walk;
  SplashBuffers splash;
  RidgeTrace ridge;           // the trace along the jet's own direction, where no region was found
  RidgeJetBuffers ridge_jet;  // its width and contrast, measured for the walk beyond it
  std::vector<RidgeSeed> ridge_seeds;  // where a far jet's water first shows, for the trace
  RidgeSeedBuffers seed_buffers;       // scratch: the arcs they are sought on
  FrameScales scales;

  // Works out the scales for frame_size and sizes every buffer for them;
  // nothing when already done for that size.
  void prepare(const LandingDetectorParams& params, cv::Size frame_size);
};

}  // namespace firetrack::vision::detail
