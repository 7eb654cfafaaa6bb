#pragma once
// Beyond the coherent jet: the walk along its predicted path through the
// droplets, the splash candidates along that walk, each candidate's centre
// and radius, and the checks that decide whether it is the landing point.
// Internal to the landing detector (src/vision/landing_detector.cpp).

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "landing_path.hpp"

namespace firetrack::vision::detail {

// Splash candidates looked at along the walk, nozzle side first.
inline constexpr std::size_t kMaxSplashCandidates = 4;

// The walk's record, kept between frames.
struct WalkBuffers {
  std::vector<double> offset;         // per step: the water's offset across the path
  std::vector<double> width;          // per step: how many pixels across are water
  std::vector<std::uint8_t> droplet;  // per step: 1 where a droplet was seen
  std::vector<double> band;           // scratch: the band's grey, for the ground's median
};

// Where along the walk the water widens into a splash.
struct SplashCandidate {
  double along_a = 0.0;    // the run's widest step, along the path's line
  double offset_px = 0.0;  // the water's offset across the path there
  double first_a = 0.0;    // the run's first and last steps
  double last_a = 0.0;
};

// The splash search's buffers, kept between frames.
struct SplashBuffers {
  std::vector<double> smoothed;  // the walk's water width, averaged along
  std::vector<SplashCandidate> candidates;
  std::vector<float> map;             // contrast over the ground, row-major over `box`
  std::vector<std::uint8_t> samples;  // scratch: grey samples for the ground's median
  std::vector<double> ring_sum;
  std::vector<double> ring_count;
  cv::Rect box;
};

struct WalkSettings {
  double jet_width_px = 6.0;            // the coherent jet's, across it
  double droplet_contrast_grey = 50.0;  // a droplet: this far above the local ground,
  double droplet_ground_sigmas = 4.5;   // and this many of the ground's robust sigmas
  double water_contrast_grey = 30.0;    // any water (spray, mist), for the width and mass
  double max_red_over_blue = 30.0;      // redder than this is fire, not water
  int band_half_width_px = 70;          // across the path, for the local ground
  double corridor_growth = 0.1;         // the corridor widens by this per pixel walked
  double corridor_max_px = 30.0;        // and is at most this wide either side
  double max_gap_px = 30.0;             // this far without water ends the walk
  double max_walk_px = 400.0;
};

struct WalkResult {
  double start_a = 0.0;       // along the path's line, where the walk began (step 0)
  double last_water_a = 0.0;  // the last step with water
  bool left_frame = false;    // the walk reached the frame's edge
};

// Walks the path one pixel a step from start_a, recording per step the
// water across the corridor, until max_gap_px pass without water (a
// droplet, or water at least twice the jet's width: a splash's mist may be
// fainter than any droplet) or the path leaves the frame.
void walk_path(const cv::Mat& frame, const cv::Mat& grey, const JetPath& path, double start_a,
               const WalkSettings& settings, WalkBuffers& buffers, WalkResult& result);

struct SplashSettings {
  double min_radius_px = 5.0;
  double max_radius_px = 48.0;
  double min_candidate_width_px = 10.0;  // water this wide across the corridor makes a candidate
  double map_floor_grey = 10.0;          // contrast at most this over the ground counts as ground
  double max_red_over_blue = 30.0;
  double jet_width_px = 6.0;
};

// Where along the walk the water widens into a splash, nozzle side first,
// into buffers.candidates: each run of steps whose water, averaged over a
// short window, is at least min_candidate_width_px wide, seeded at its
// widest step; and the widest water near where the water ends, if in no
// run (the corridor may cut a small splash's chords). At most
// max_candidates.
void list_splash_candidates(const WalkResult& walk, const WalkBuffers& walk_buffers,
                            const SplashSettings& settings, std::size_t max_candidates,
                            SplashBuffers& buffers);

// The rings the splash's radius search sums over (SplashBuffers::ring_sum),
// for a largest splash of max_radius_px.
std::size_t splash_ring_count(double max_radius_px);

struct SplashFinding {
  bool located = false;
  cv::Point2d centre_px;
  double radius_px = 0.0;
  bool radius_at_limit = false;  // the water did not fade within the search's reach
  double along_a = 0.0;          // the centre's position along the path's line
  double path_offset_px = 0.0;   // the centre's offset across the path
  double disc_contrast = 0.0;    // mean contrast over the disc, clear of the stream's corridor
  double coverage = 0.0;         // the share of that disc above the ground
  double stream_share = 0.0;     // the arriving stream's share of the disc's water
  double last_shift_px = 0.0;    // the refinement's last move
};

// The splash about a candidate: first the water's plain centroid at the
// largest splash's scale, which moves a seed on the droplets into the
// splash; then twice the radius (where the water fades, over the far half
// of rings about the centre, which the arriving stream never reaches) and
// the centre (the water's centroid over 1.25 radii with the arriving
// stream's share removed).
void find_splash(const cv::Mat& frame, const cv::Mat& grey, const JetPath& path,
                 const SplashCandidate& candidate, const SplashSettings& settings,
                 SplashBuffers& buffers, SplashFinding& finding);

// The shares of the walk's steps from from_a over length_px that hold
// water (a droplet, or water at least wide_px wide; past the frame's edge,
// where nothing is known, every step), and that hold a narrow run of
// droplets (the stream).
struct WaterShares {
  double water = 0.0;
  double stream = 0.0;
};
WaterShares water_shares(const WalkResult& walk, const WalkBuffers& walk_buffers, double from_a,
                         double length_px, double wide_px);

}  // namespace firetrack::vision::detail
