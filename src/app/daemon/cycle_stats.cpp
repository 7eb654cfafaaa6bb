#include "firetrack/app/daemon/cycle_stats.hpp"

#include <algorithm>

namespace firetrack::app {

CycleStats::CycleStats(double budget_us, std::size_t window_cycles)
    : budget_us_(budget_us), window_us_(std::max<std::size_t>(window_cycles, 1)) {
  scratch_us_.reserve(window_us_.size());
}

void CycleStats::record(double work_us) {
  window_us_[next_] = work_us;
  next_ = (next_ + 1) % window_us_.size();
  filled_ = std::min(filled_ + 1, window_us_.size());
  ++cycles_;
  if (work_us > budget_us_) ++overruns_;
}

CycleSummary CycleStats::summary() {
  CycleSummary summary;
  summary.cycles = cycles_;
  summary.overruns = overruns_;
  if (filled_ == 0) return summary;
  scratch_us_.assign(window_us_.begin(), window_us_.begin() + static_cast<std::ptrdiff_t>(filled_));
  const auto at = [&](double share) {
    const auto index = static_cast<std::ptrdiff_t>(share * static_cast<double>(filled_ - 1) + 0.5);
    std::nth_element(scratch_us_.begin(), scratch_us_.begin() + index, scratch_us_.end());
    return scratch_us_[static_cast<std::size_t>(index)];
  };
  summary.p50_us = at(0.5);
  summary.p99_us = at(0.99);
  summary.max_us = *std::max_element(scratch_us_.begin(), scratch_us_.end());
  return summary;
}

}  // namespace firetrack::app
