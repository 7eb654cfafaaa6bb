#include "firetrack/campaign/campaign_progress.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "firetrack/campaign/campaign_summary.hpp"

namespace firetrack::campaign {
namespace {

constexpr std::size_t kBarWidth = 30;

std::string clock_text(double seconds) {
  const long long whole = std::llround(std::max(seconds, 0.0));
  std::ostringstream text;
  text << whole / 60 << ":" << std::setw(2) << std::setfill('0') << whole % 60;
  return text.str();
}

}  // namespace

CampaignProgress::CampaignProgress(std::ostream& out, std::size_t trials, bool terminal)
    : out_(out), trials_(trials), terminal_(terminal), started_(std::chrono::steady_clock::now()) {
  if (terminal_) out_ << bar(0, trials_, 0, 0.0) << std::flush;
}

std::string CampaignProgress::bar(std::size_t done, std::size_t trials, std::size_t extinguished,
                                  double elapsed_s) {
  const std::size_t filled = trials == 0 ? kBarWidth : kBarWidth * done / trials;
  std::ostringstream text;
  text << "[" << std::string(filled, '#') << std::string(kBarWidth - filled, '.') << "] " << done
       << "/" << trials << " trials, " << extinguished << " extinguished, "
       << clock_text(elapsed_s);
  if (done > 0 && done < trials) {
    const double left_s =
        elapsed_s / static_cast<double>(done) * static_cast<double>(trials - done);
    text << ", about " << clock_text(left_s) << " left";
  }
  return text.str();
}

std::string CampaignProgress::line(const TrialResult& result, std::size_t done,
                                   std::size_t trials) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << "trial " << done << "/" << trials << " (index "
       << result.index << ", seed " << result.seed << "): " << result.cause;
  if (result.extinguished_s) text << " at " << *result.extinguished_s << " s";
  if (result.final_landing_error_m) {
    text << std::setprecision(2) << ", final landing error " << *result.final_landing_error_m
         << " m";
  }
  if (!result.detail.empty()) text << ": " << result.detail;
  return text.str();
}

void CampaignProgress::trial_ended(const TrialResult& result) {
  ++done_;
  if (result.cause == kExtinguished) ++extinguished_;
  if (terminal_) {
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    // Clear to the end of the line: the new text may be shorter.
    out_ << "\r" << bar(done_, trials_, extinguished_, elapsed_s) << "\033[K" << std::flush;
  } else {
    out_ << line(result, done_, trials_) << "\n" << std::flush;
  }
}

void CampaignProgress::finish() {
  if (terminal_) out_ << "\n" << std::flush;
}

}  // namespace firetrack::campaign
