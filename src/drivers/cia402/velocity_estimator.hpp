#pragma once
// The joint's speed from successive position samples: the slope across a
// short window (at least two samples), so that one late TPDO does not make
// a spike and a standstill reads as exactly zero.

#include <deque>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers {

class VelocityEstimator {
 public:
  explicit VelocityEstimator(hal::Duration window) : window_(window) {}

  void add(hal::Timestamp at, double position_deg) {
    samples_.push_back({at, position_deg});
    // Keep one sample older than the window, so that a slow TPDO rate still
    // leaves two to compare.
    while (samples_.size() > 2 && samples_[1].at <= at - window_) samples_.pop_front();
  }
  void clear() { samples_.clear(); }

  double velocity_dps() const {
    if (samples_.size() < 2) return 0.0;
    const Sample& first = samples_.front();
    const Sample& last = samples_.back();
    const double span_s = hal::seconds(last.at - first.at);
    return span_s > 0.0 ? (last.position_deg - first.position_deg) / span_s : 0.0;
  }

 private:
  struct Sample {
    hal::Timestamp at;
    double position_deg;
  };
  hal::Duration window_;
  std::deque<Sample> samples_;
};

}  // namespace firetrack::drivers
