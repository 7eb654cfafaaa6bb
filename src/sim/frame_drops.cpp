#include "frame_drops.hpp"

#include <algorithm>

namespace firetrack::sim {

FrameDrops::FrameDrops(double drop_probability, double mean_burst_frames, std::uint64_t seed)
    : random_(seed) {
  const double p = std::clamp(drop_probability, 0.0, 0.99);
  const double burst = std::max(mean_burst_frames, 1.0);
  end_probability_ = 1.0 / burst;
  // In the chain's steady state the lost share is start / (start + end):
  // p for start = p end / (1 - p).
  start_probability_ = std::min(1.0, p * end_probability_ / (1.0 - p));
}

bool FrameDrops::next_lost() {
  if (!(start_probability_ > 0.0)) return false;
  const double draw = std::uniform_real_distribution<double>(0.0, 1.0)(random_);
  losing_ = losing_ ? draw >= end_probability_ : draw < start_probability_;
  return losing_;
}

}  // namespace firetrack::sim
