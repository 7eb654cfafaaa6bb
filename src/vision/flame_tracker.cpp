#include "firetrack/vision/flame_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace firetrack::vision {

namespace {

// A robust coefficient of variation of the values whose `use` flag is set:
// 1.4826 x the median absolute deviation over the median (the standard
// deviation's estimate for normal scatter). A flame's pulsing moves every
// sample; a frame where the threshold joined a neighbour to a steady blob
// (embers, a hot object beside something) moves one, and is ignored.
double robust_variation(const std::vector<double>& values, const std::vector<bool>& use,
                        std::vector<double>& scratch) {
  scratch.clear();
  for (std::size_t index = 0; index < values.size(); ++index) {
    if (use[index]) scratch.push_back(values[index]);
  }
  if (scratch.size() < 2) return 0.0;
  auto median_of = [](std::vector<double>& v) {
    const std::size_t middle = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(middle), v.end());
    const double upper = v[middle];
    if (v.size() % 2 == 1) return upper;
    const double lower =
        *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(middle));
    return 0.5 * (lower + upper);
  };
  const double median = median_of(scratch);
  if (!(median > 0.0)) return 0.0;
  for (double& value : scratch) value = std::abs(value - median);
  return 1.4826 * median_of(scratch) / median;
}

}  // namespace

std::string validate(const FlameTrackerParams& params) {
  if (params.window_frames < 2 || params.window_frames > 64) return "window_frames must be 2 to 64";
  if (params.confirm_hits < 2) return "confirm_hits must be at least 2: one frame never confirms";
  if (params.confirm_hits > params.window_frames)
    return "confirm_hits must not exceed window_frames";
  if (!(params.match_distance_fraction > 0.0) || !(params.position_tolerance_fraction > 0.0)) {
    return "match_distance_fraction and position_tolerance_fraction must be positive";
  }
  if (!(params.min_flicker >= 0.0)) return "min_flicker must not be negative";
  return {};
}

FlameTracker::FlameTracker(const FlameTrackerParams& params) : params_(params) {
  // An invalid set would let a single frame confirm: refuse it outright.
  if (const std::string problem = validate(params_); !problem.empty()) {
    throw std::invalid_argument("flame tracker: " + problem);
  }
}

void FlameTracker::reset() {
  flames_.clear();
  histories_.clear();
}

bool FlameTracker::any_confirmed() const {
  return std::any_of(flames_.begin(), flames_.end(),
                     [](const TrackedFlame& flame) { return flame.confirmed; });
}

void FlameTracker::record(std::size_t track, const FlameCandidate* candidate) {
  History& history = histories_[track];
  const auto slot = static_cast<std::size_t>(ring_position_);
  history.hit[slot] = candidate != nullptr;
  if (candidate != nullptr) {
    history.base[slot] = candidate->bottom_px;
    history.radiance[slot] = candidate->radiant_sum;
    flames_[track].latest = *candidate;
    flames_[track].frames_since_seen = 0;
  } else {
    ++flames_[track].frames_since_seen;
  }
}

void FlameTracker::evaluate(std::size_t track, double diagonal_px) {
  const History& history = histories_[track];
  TrackedFlame& flame = flames_[track];
  flame.hits_in_window = static_cast<int>(std::count(history.hit.begin(), history.hit.end(), true));

  cv::Point2d mean_base{0.0, 0.0};
  for (std::size_t slot = 0; slot < history.hit.size(); ++slot) {
    if (history.hit[slot]) mean_base += history.base[slot];
  }
  bool consistent = flame.hits_in_window > 0;
  if (consistent) {
    mean_base *= 1.0 / flame.hits_in_window;
    const double tolerance_px = params_.position_tolerance_fraction * diagonal_px;
    for (std::size_t slot = 0; slot < history.hit.size(); ++slot) {
      if (history.hit[slot] && cv::norm(history.base[slot] - mean_base) > tolerance_px)
        consistent = false;
    }
  }
  flame.flicker = robust_variation(history.radiance, history.hit, scratch_);
  const bool flickers = !params_.require_flicker || flame.flicker >= params_.min_flicker;
  flame.confirmed = flame.hits_in_window >= params_.confirm_hits && consistent && flickers;
}

void FlameTracker::update(const FlameDetection& detection, cv::Size frame_size) {
  const auto window = static_cast<std::size_t>(params_.window_frames);
  ring_position_ = (ring_position_ + 1) % params_.window_frames;
  const double diagonal_px = std::hypot(frame_size.width, frame_size.height);
  const double gate_px = params_.match_distance_fraction * diagonal_px;

  // Greedy nearest-first matching of detections to tracks within the gate.
  const auto& candidates = detection.candidates;
  assignment_.assign(candidates.size(), -1);
  track_taken_.assign(flames_.size(), false);
  for (;;) {
    double best_distance = gate_px;
    int best_track = -1;
    int best_candidate = -1;
    for (std::size_t track = 0; track < flames_.size(); ++track) {
      if (track_taken_[track]) continue;
      for (std::size_t index = 0; index < candidates.size(); ++index) {
        if (assignment_[index] >= 0) continue;
        const double distance =
            cv::norm(candidates[index].bottom_px - flames_[track].latest.bottom_px);
        if (distance <= best_distance) {
          best_distance = distance;
          best_track = static_cast<int>(track);
          best_candidate = static_cast<int>(index);
        }
      }
    }
    if (best_track < 0) break;
    assignment_[static_cast<std::size_t>(best_candidate)] = best_track;
    track_taken_[static_cast<std::size_t>(best_track)] = true;
  }

  for (std::size_t track = 0; track < flames_.size(); ++track) {
    const FlameCandidate* matched = nullptr;
    for (std::size_t index = 0; index < candidates.size(); ++index) {
      if (assignment_[index] == static_cast<int>(track)) matched = &candidates[index];
    }
    record(track, matched);
  }
  for (std::size_t index = 0; index < candidates.size(); ++index) {
    if (assignment_[index] >= 0) continue;
    TrackedFlame flame;
    flame.id = next_id_++;
    flames_.push_back(flame);
    histories_.emplace_back(window);
    record(flames_.size() - 1, &candidates[index]);
  }

  // Drop tracks with no hit left in the window; evaluate the rest.
  std::size_t kept = 0;
  for (std::size_t track = 0; track < flames_.size(); ++track) {
    if (flames_[track].frames_since_seen >= params_.window_frames) continue;
    if (kept != track) {
      flames_[kept] = std::move(flames_[track]);
      histories_[kept] = std::move(histories_[track]);
    }
    evaluate(kept, diagonal_px);
    ++kept;
  }
  flames_.resize(kept);
  histories_.resize(kept);
}

}  // namespace firetrack::vision
