#include "firetrack/campaign/campaign_summary.hpp"

#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>

#include "firetrack/common/statistics.hpp"

namespace firetrack::campaign {
namespace {

constexpr double kP90 = 0.9;

std::vector<double> present(const std::vector<TrialResult>& trials,
                            std::optional<double> TrialResult::*member) {
  std::vector<double> values;
  for (const TrialResult& trial : trials) {
    if (trial.*member) values.push_back(*(trial.*member));
  }
  return values;
}

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

std::string fixed(double value, int decimals) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(decimals) << value;
  return text.str();
}

std::string or_dash(const std::optional<double>& value, int decimals, const std::string& unit) {
  return value ? fixed(*value, decimals) + " " + unit : "-";
}

// "median 17.4 s, p90 28.1 s (190 trials)"
std::string median_p90(const Spread& spread, int decimals, const std::string& unit) {
  return "median " + or_dash(spread.median, decimals, unit) + ", p90 " +
         or_dash(spread.p90, decimals, unit) + "  (" + std::to_string(spread.count) + " trials)";
}

}  // namespace

Spread spread_of(const std::vector<double>& values) {
  Spread spread;
  spread.count = values.size();
  spread.median = median(values);
  spread.p90 = percentile(values, kP90);
  spread.total = std::accumulate(values.begin(), values.end(), 0.0);
  if (!values.empty()) spread.mean = spread.total / static_cast<double>(values.size());
  return spread;
}

CampaignSummary summarise(const std::vector<TrialResult>& trials, double flow_l_per_s) {
  CampaignSummary summary;
  summary.trials = trials.size();
  summary.flow_l_per_s = flow_l_per_s;
  const std::vector<std::string>& causes = all_causes();
  for (std::size_t i = 1; i < causes.size(); ++i) summary.failures.emplace_back(causes[i], 0);
  for (const TrialResult& trial : trials) {
    if (trial.cause == kExtinguished) {
      ++summary.extinguished;
      continue;
    }
    for (auto& [cause, count] : summary.failures) {
      if (cause == trial.cause) ++count;
    }
  }
  if (!trials.empty()) {
    summary.extinguished_fraction =
        static_cast<double>(summary.extinguished) / static_cast<double>(trials.size());
  }
  summary.water_on_target_s = spread_of(present(trials, &TrialResult::water_on_target_s));
  summary.extinguish_s = spread_of(present(trials, &TrialResult::extinguished_s));
  summary.first_landing_error_m = spread_of(present(trials, &TrialResult::first_landing_error_m));
  summary.final_landing_error_m = spread_of(present(trials, &TrialResult::final_landing_error_m));
  std::vector<double> off_target;
  for (const TrialResult& trial : trials) {
    if (trial.has_report) off_target.push_back(trial.off_target_water_s);
  }
  summary.off_target_water_s = spread_of(off_target);
  return summary;
}

nlohmann::json to_json(const CampaignSummary& summary) {
  nlohmann::json failures = nlohmann::json::object();
  for (const auto& [cause, count] : summary.failures) failures[cause] = count;
  auto litres = [&](const std::optional<double>& seconds) {
    return seconds ? nlohmann::json(*seconds * summary.flow_l_per_s) : nlohmann::json(nullptr);
  };
  const Spread& off = summary.off_target_water_s;
  return {{"trials", summary.trials},
          {"extinguished", summary.extinguished},
          {"extinguished_fraction", summary.extinguished_fraction},
          {"failures", failures},
          {"water_on_target_trials", summary.water_on_target_s.count},
          {"water_on_target_s_median", optional_number(summary.water_on_target_s.median)},
          {"water_on_target_s_p90", optional_number(summary.water_on_target_s.p90)},
          {"extinguish_s_mean", optional_number(summary.extinguish_s.mean)},
          {"extinguish_s_median", optional_number(summary.extinguish_s.median)},
          {"first_landing_error_m_median", optional_number(summary.first_landing_error_m.median)},
          {"first_landing_error_m_p90", optional_number(summary.first_landing_error_m.p90)},
          {"final_landing_error_m_median", optional_number(summary.final_landing_error_m.median)},
          {"final_landing_error_m_p90", optional_number(summary.final_landing_error_m.p90)},
          {"off_target_water_s_median", optional_number(off.median)},
          {"off_target_water_s_p90", optional_number(off.p90)},
          {"off_target_water_s_total", off.total},
          {"off_target_water_l_median", litres(off.median)},
          {"off_target_water_l_total", off.total * summary.flow_l_per_s},
          {"flow_l_per_s", summary.flow_l_per_s}};
}

std::string minutes_and_seconds(double seconds) {
  const long long whole = std::llround(seconds);
  if (whole < 60) return std::to_string(whole) + " s";
  return std::to_string(whole / 60) + " min " + std::to_string(whole % 60) + " s";
}

std::string summary_table(const CampaignSummary& summary) {
  std::ostringstream text;
  const auto row = [&](const std::string& name, const std::string& value) {
    text << "  " << std::left << std::setw(34) << name << value << "\n";
  };
  row("trials", std::to_string(summary.trials));
  row("extinguished", std::to_string(summary.extinguished) + "  (" +
                          fixed(100.0 * summary.extinguished_fraction, 1) + " %)");
  text << "  failures by cause\n";
  for (const auto& [cause, count] : summary.failures) row("  " + cause, std::to_string(count));
  row("alarm to water on target", median_p90(summary.water_on_target_s, 1, "s"));
  const Spread& out = summary.extinguish_s;
  row("time to extinguish", out.mean
                                ? "mean " + minutes_and_seconds(*out.mean) + " (" +
                                      fixed(*out.mean, 1) + " s), median " + fixed(*out.median, 1) +
                                      " s  (" + std::to_string(out.count) + " trials)"
                                : std::string("-"));
  row("first landing error", median_p90(summary.first_landing_error_m, 2, "m"));
  row("final landing error", median_p90(summary.final_landing_error_m, 2, "m"));
  const Spread& off = summary.off_target_water_s;
  const double flow = summary.flow_l_per_s;
  row("water off target",
      off.median
          ? "median " + fixed(*off.median, 1) + " s (" + fixed(*off.median * flow, 0) +
                " L), p90 " + fixed(*off.p90, 1) + " s (" + fixed(*off.p90 * flow, 0) +
                " L), total " + fixed(off.total, 0) + " s (" + fixed(off.total * flow, 0) + " L)"
          : std::string("-"));
  return text.str();
}

}  // namespace firetrack::campaign
