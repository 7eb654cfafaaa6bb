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
  // Flicker: the coefficient of variation of area or of mean brightness over
  // the window's hits must reach min_flicker.
  bool require_flicker = true;
  // 0.008 separates a steady hot object (at most 0.006 with sensor noise
  // sigma 5) from flames that flicker (at least 0.009 over any 7-frame window
  // for the generator's flicker 0.2 and above); see docs/vision.md.
  double min_flicker = 0.008;
};

// Checks the parameters; returns an empty string or what is wrong.
std::string validate(const FlameTrackerParams& params);

struct TrackedFlame {
  std::uint32_t id = 0;
  FlameCandidate latest;  // the most recent detection
  int hits_in_window = 0;
  double flicker = 0.0;  // the larger coefficient of variation (area, brightness)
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
        : hit(window, false),
          base(window),
          height(window, 0.0),
          area(window, 0.0),
          brightness(window, 0.0) {}
    std::vector<bool> hit;  // ring of window_frames entries
    std::vector<cv::Point2d> base;
    std::vector<double> height;
    std::vector<double> area;
    std::vector<double> brightness;
  };
  void record(std::size_t track, const FlameCandidate* candidate);
  void evaluate(std::size_t track, double diagonal_px);

  FlameTrackerParams params_;
  std::vector<TrackedFlame> flames_;
  std::vector<History> histories_;
  std::vector<int> assignment_;  // per detection: track index or -1
  std::vector<bool> track_taken_;
  std::uint32_t next_id_ = 1;
  int ring_position_ = 0;
};

}  // namespace firetrack::vision
