#pragma once
// The control cycle's own work time, per cycle: the median, 99th
// percentile and maximum over a recent window, and the overruns (cycles
// over the budget) since start. Recording is allocation-free; the summary
// is computed on request (about once a second), not every cycle.

#include <cstdint>
#include <vector>

namespace firetrack::app {

struct CycleSummary {
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;  // over the window
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;  // since start
};

class CycleStats {
 public:
  CycleStats(double budget_us, std::size_t window_cycles);
  void record(double work_us);
  CycleSummary summary();
  double budget_us() const { return budget_us_; }

 private:
  double budget_us_;
  std::vector<double> window_us_;  // a ring
  std::vector<double> scratch_us_;
  std::size_t next_ = 0;
  std::size_t filled_ = 0;
  std::uint64_t cycles_ = 0;
  std::uint64_t overruns_ = 0;
};

}  // namespace firetrack::app
