#include "firetrack/app/daemon/cycle_stats.hpp"

#include <algorithm>
#include <span>

#include "firetrack/common/statistics.hpp"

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
  // In place on the scratch copy: no allocation once a second.
  const std::span<double> window(scratch_us_);
  summary.p50_us = percentile_in_place(window, 0.5).value_or(0.0);
  summary.p99_us = percentile_in_place(window, 0.99).value_or(0.0);
  summary.max_us = *std::max_element(scratch_us_.begin(), scratch_us_.end());
  return summary;
}

}  // namespace firetrack::app
