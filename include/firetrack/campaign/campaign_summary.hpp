#pragma once
// The figures of a campaign, as the paper reports its test series: how
// many fires went out, why the others did not, how soon the water was on
// the fire and how close it landed, how much water went elsewhere.
// common::median and percentile throughout; nothing from the controller's
// belief, only the trials' reports.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firetrack/campaign/trial_result.hpp"

namespace firetrack::campaign {

// A figure over the trials that have it.
struct Spread {
  std::size_t count = 0;
  std::optional<double> median;
  std::optional<double> p90;
  std::optional<double> mean;
  double total = 0.0;
};

Spread spread_of(const std::vector<double>& values);

struct CampaignSummary {
  std::size_t trials = 0;
  std::size_t extinguished = 0;
  double extinguished_fraction = 0.0;  // of all trials; 0 where there are none
  // Every failure cause (all_causes() but the first) with its count, in
  // that order, zeros too.
  std::vector<std::pair<std::string, std::size_t>> failures;
  Spread water_on_target_s;  // alarm to the splash first on the fire
  Spread extinguish_s;       // alarm to the fire out
  Spread first_landing_error_m;
  Spread final_landing_error_m;
  Spread off_target_water_s;  // over every trial with a report
  double flow_l_per_s = 0.0;  // litres = seconds times this
};

CampaignSummary summarise(const std::vector<TrialResult>& trials, double flow_l_per_s);

// The summary for --json: extinguished_fraction, water_on_target_s_median,
// ..._p90, final_landing_error_m_median, ..._p90, extinguish_s_mean,
// off_target_water_s_median and the rest; null where no trial has the figure.
nlohmann::json to_json(const CampaignSummary& summary);

// The table a person reads, like the paper's.
std::string summary_table(const CampaignSummary& summary);

// 113 -> "1 min 53 s".
std::string minutes_and_seconds(double seconds);

}  // namespace firetrack::campaign
