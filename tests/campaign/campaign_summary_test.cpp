// The campaign's figures on trials whose results are known: counts by
// cause, medians and 90th percentiles by common::percentile's rule (linear
// between ranks), the mean time to extinguish, litres from seconds, and the
// cause of a trial read from its report.

#include "firetrack/campaign/campaign_summary.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

using firetrack::campaign::CampaignSummary;
using firetrack::campaign::result_from_report;
using firetrack::campaign::summarise;
using firetrack::campaign::TrialResult;
using testing::HasSubstr;

TrialResult trial(const char* cause, std::optional<double> on_target_s,
                  std::optional<double> extinguished_s, std::optional<double> final_error_m,
                  double off_target_s) {
  TrialResult result;
  result.cause = cause;
  result.has_report = true;
  result.water_on_target_s = on_target_s;
  result.extinguished_s = extinguished_s;
  result.first_landing_error_m = final_error_m ? std::optional(*final_error_m * 4.0) : std::nullopt;
  result.final_landing_error_m = final_error_m;
  result.off_target_water_s = off_target_s;
  return result;
}

std::vector<TrialResult> known_trials() {
  using namespace firetrack::campaign;
  std::vector<TrialResult> trials{
      trial(kExtinguished, 10.0, 100.0, 0.1, 2.0),
      trial(kExtinguished, 20.0, 110.0, 0.2, 4.0),
      trial(kExtinguished, 30.0, 129.0, 0.3, 6.0),
      trial(kNotExtinguished, 40.0, std::nullopt, 1.0, 100.0),
      trial(kNoWaterOnTarget, std::nullopt, std::nullopt, 5.0, 178.0),
  };
  TrialResult crashed;
  crashed.cause = kCrashed;
  trials.push_back(crashed);
  return trials;
}

TEST(CampaignSummary, CountsEachCauseAndTheShareExtinguished) {
  const CampaignSummary summary = summarise(known_trials(), 25.0);
  EXPECT_EQ(summary.trials, 6u);
  EXPECT_EQ(summary.extinguished, 3u);
  EXPECT_DOUBLE_EQ(summary.extinguished_fraction, 0.5);
  std::map<std::string, std::size_t> failures(summary.failures.begin(), summary.failures.end());
  EXPECT_EQ(failures.at("not extinguished"), 1u);
  EXPECT_EQ(failures.at("no water on target"), 1u);
  EXPECT_EQ(failures.at("crashed"), 1u);
  EXPECT_EQ(failures.at("hung"), 0u);
  EXPECT_EQ(failures.at("fault"), 0u);
  EXPECT_FALSE(failures.contains("extinguished"));
}

TEST(CampaignSummary, SpreadsAreOverTheTrialsThatHaveTheFigure) {
  const CampaignSummary summary = summarise(known_trials(), 25.0);
  // 10, 20, 30, 40: median 25, p90 at rank 2.7 = 30 + 0.7 * 10.
  EXPECT_EQ(summary.water_on_target_s.count, 4u);
  EXPECT_DOUBLE_EQ(*summary.water_on_target_s.median, 25.0);
  EXPECT_DOUBLE_EQ(*summary.water_on_target_s.p90, 37.0);
  // 100, 110, 129: the mean the paper reports, 1 min 53 s.
  EXPECT_DOUBLE_EQ(*summary.extinguish_s.mean, 113.0);
  EXPECT_EQ(firetrack::campaign::minutes_and_seconds(*summary.extinguish_s.mean), "1 min 53 s");
  // 0.1, 0.2, 0.3, 1.0, 5.0: median 0.3, p90 at rank 3.6 = 1 + 0.6 * 4.
  EXPECT_DOUBLE_EQ(*summary.final_landing_error_m.median, 0.3);
  EXPECT_DOUBLE_EQ(*summary.final_landing_error_m.p90, 3.4);
  EXPECT_DOUBLE_EQ(*summary.first_landing_error_m.median, 1.2);
  // Off target over the five reports (the crashed trial has none): 2, 4, 6,
  // 100, 178.
  EXPECT_EQ(summary.off_target_water_s.count, 5u);
  EXPECT_DOUBLE_EQ(*summary.off_target_water_s.median, 6.0);
  EXPECT_DOUBLE_EQ(summary.off_target_water_s.total, 290.0);
}

TEST(CampaignSummary, TheJsonHasTheIssuesFiguresAndLitres) {
  const nlohmann::json json = to_json(summarise(known_trials(), 25.0));
  EXPECT_DOUBLE_EQ(json.at("extinguished_fraction").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(json.at("water_on_target_s_median").get<double>(), 25.0);
  EXPECT_DOUBLE_EQ(json.at("water_on_target_s_p90").get<double>(), 37.0);
  EXPECT_DOUBLE_EQ(json.at("final_landing_error_m_median").get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(json.at("final_landing_error_m_p90").get<double>(), 3.4);
  EXPECT_DOUBLE_EQ(json.at("extinguish_s_mean").get<double>(), 113.0);
  EXPECT_DOUBLE_EQ(json.at("off_target_water_s_median").get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(json.at("off_target_water_l_median").get<double>(), 150.0);
  EXPECT_DOUBLE_EQ(json.at("off_target_water_l_total").get<double>(), 7250.0);
  EXPECT_EQ(json.at("failures").at("crashed").get<int>(), 1);
}

TEST(CampaignSummary, NoTrialWithAFigureGivesNullNotZero) {
  const nlohmann::json json = to_json(summarise({}, 25.0));
  EXPECT_TRUE(json.at("water_on_target_s_median").is_null());
  EXPECT_TRUE(json.at("extinguish_s_mean").is_null());
  EXPECT_EQ(json.at("extinguished_fraction").get<double>(), 0.0);
}

TEST(CampaignSummary, TheTableReadsLikeThePapers) {
  const std::string table = summary_table(summarise(known_trials(), 25.0));
  EXPECT_THAT(table, HasSubstr("  extinguished                      3  (50.0 %)\n"));
  EXPECT_THAT(table, HasSubstr("mean 1 min 53 s (113.0 s)"));
  EXPECT_THAT(table, HasSubstr("median 25.0 s, p90 37.0 s  (4 trials)"));
  EXPECT_THAT(table, HasSubstr("median 6.0 s (150 L)"));
  EXPECT_THAT(table, HasSubstr("crashed"));
}

// The cause from a report, as firetrack-sim --json writes it.
nlohmann::json report(const char* outcome, nlohmann::json fire) {
  return {{"outcome", outcome},
          {"fires", nlohmann::json::array({fire})},
          {"off_target_water_s", 12.5},
          {"water_released_s", 40.0},
          {"wall_s", 3.0}};
}

TEST(TrialResult, TheCauseIsReadFromTheWorldsReport) {
  using namespace firetrack::campaign;
  const nlohmann::json reached{{"detected_s", 10.0},
                               {"water_on_target_s", 20.0},
                               {"extinguished_s", 30.0},
                               {"first_landing_error_m", 3.0},
                               {"final_landing_error_m", 0.2}};
  const TrialResult out = result_from_report(4, 99, nullptr, report("extinguished", reached));
  EXPECT_EQ(out.cause, kExtinguished);
  EXPECT_EQ(out.index, 4u);
  EXPECT_EQ(out.seed, 99u);
  EXPECT_EQ(out.extinguished_s, 30.0);
  EXPECT_EQ(out.final_landing_error_m, 0.2);
  EXPECT_EQ(out.off_target_water_s, 12.5);

  nlohmann::json burning = reached;
  burning["extinguished_s"] = nullptr;
  EXPECT_EQ(result_from_report(0, 0, nullptr, report("burning", burning)).cause, kNotExtinguished);
  burning["water_on_target_s"] = nullptr;
  EXPECT_EQ(result_from_report(0, 0, nullptr, report("burning", burning)).cause, kNoWaterOnTarget);
  nlohmann::json beyond = report("burning", burning);
  beyond["transitions"] = {{{"from", "locate"}, {"to", "scan"}, {"reason", "fire_outside_radius"}}};
  EXPECT_EQ(result_from_report(0, 0, nullptr, beyond).cause, kLocalisedOutside);
  burning["detected_s"] = nullptr;
  EXPECT_EQ(result_from_report(0, 0, nullptr, report("burning", burning)).cause, kNotFound);
  EXPECT_EQ(result_from_report(0, 0, nullptr, report("fault", reached)).cause, kFault);
  nlohmann::json unreachable = burning;
  unreachable["out_of_reach"] = true;
  EXPECT_EQ(result_from_report(0, 0, nullptr, report("burning", unreachable)).cause, kOutOfReach);
}

}  // namespace
