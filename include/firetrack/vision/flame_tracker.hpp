#pragma once
// Temporal confirmation of flames: a flame is confirmed only when seen in N
// of the last M usable frames at a consistent position, and (where the
// flicker cue is on) when its area or brightness varies as a flame's does.
// A single-frame glint never confirms; a steady hot object fails the
// flicker cue. Several flames are tracked at once, each with a stable id.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "firetrack/vision/flame_detector.hpp"

namespace firetrack::vision {

struct FlameTrackerParams {
  int confirm_hits = 5;   // N
  int window_frames = 7;  // M
  // A detection joins a track when its base lies within this share of the
  // image diagonal from the track's last base.
  double match_distance_fraction = 0.03;
  // The bases of a track's hits in the window must stay within this share
  // of the image diagonal of their mean (a consistent position).
  double position_tolerance_fraction = 0.015;
  // Flicker: the robust coefficient of variation (1.4826 x the median
  // absolute deviation over the median) of the blob's radiant sum over the
  // window's hits must reach min_flicker. A flame's radiant output
  // pulses with its height at the puffing frequency (docs/vision.md,
  // "Flames", gives the argument for the value).
  bool require_flicker = true;
  double min_flicker = 0.01;
};

// Checks the parameters; returns an empty string or what is wrong.
std::string validate(const FlameTrackerParams& params);

struct TrackedFlame {
  std::uint32_t id = 0;
  FlameCandidate latest;  // the most recent detection
  int hits_in_window = 0;
  double flicker = 0.0;  // the robust coefficient of variation of the radiant sum over the window
  bool confirmed = false;
  int frames_since_seen = 0;
};

class FlameTracker {
 public:
  explicit FlameTracker(const FlameTrackerParams& params = {});

  // Feeds one usable frame's detection. An unusable frame (see
  // FlameDetection::verdict) must not be fed: it says nothing either way.
  void update(const FlameDetection& detection, cv::Size frame_size);
  // Forgets every track (after the camera moved: positions no longer match).
  void reset();

  const std::vector<TrackedFlame>& flames() const { return flames_; }
  bool any_confirmed() const;

 private:
  struct History {
    History() = default;
    explicit History(std::size_t window)
        : hit(window, false), base(window), radiance(window, 0.0) {}
    std::vector<bool> hit;  // ring of window_frames entries
    std::vector<cv::Point2d> base;
    std::vector<double> radiance;
  };
  void record(std::size_t track, const FlameCandidate* candidate);
  void evaluate(std::size_t track, double diagonal_px);

  FlameTrackerParams params_;
  std::vector<TrackedFlame> flames_;
  std::vector<History> histories_;
  std::vector<int> assignment_;  // per detection: track index or -1
  std::vector<bool> track_taken_;
  std::vector<double> scratch_;
  std::uint32_t next_id_ = 1;
  int ring_position_ = 0;
};

}  // namespace firetrack::vision
