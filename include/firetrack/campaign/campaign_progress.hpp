#pragma once
// A campaign's progress for a person, on stderr: a bar redrawn in place
// where stderr is a terminal, one plain line per trial otherwise (a log, a
// CI job), so that neither fills a file with carriage returns.

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

#include "firetrack/campaign/trial_result.hpp"

namespace firetrack::campaign {

class CampaignProgress {
 public:
  CampaignProgress(std::ostream& out, std::size_t trials, bool terminal);
  void trial_ended(const TrialResult& result);
  // Ends the bar's line.
  void finish();

  // The bar's text for `done` of `trials` (no carriage return).
  static std::string bar(std::size_t done, std::size_t trials, std::size_t extinguished,
                         double elapsed_s);
  // One trial's line.
  static std::string line(const TrialResult& result, std::size_t done, std::size_t trials);

 private:
  std::ostream& out_;
  std::size_t trials_;
  bool terminal_;
  std::size_t done_ = 0;
  std::size_t extinguished_ = 0;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace firetrack::campaign
