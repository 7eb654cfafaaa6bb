// A short campaign (label campaign, not unit): 20 trials of the default
// distributions against config/sim.toml, asserting loose versions of issue
// 17's figures. The bounds are what today's controller reaches on today's
// world with a margin (docs/simulator.md gives the figures and the issue's
// targets it misses); tighten them as the controller learns the real jet.

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::ProcessResult;
using firetrack::testing_support::run_process;

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);

// Issue 17's targets for 200 trials: 0.97, 20 s, 35 s, -, 0.5 m, 10 s.
// Today's 20 trials (2026-12-24): 0.70, 22.7 s, 30.7 s, 0.13 m, 6.4 m, 9.9 s
// on the world before its own water and fire; with them, 0.55 extinguished
// (the fires not put out are large, 1.9 to 3 m: the splash never covers
// the whole burning area, which the area-fire model asks for). With the
// front over area fires ([control.sweep]), the verify and radius changes
// (branch sweep, 2026-12-24): 0.55, 23.8 s, 27.1 s, 0.45 m, 2.86 m, 14.4 s
// (11 of 20 out; 8 not extinguished, 1 localised outside the radius): the
// share did not rise, the off-target median (14.4 s) was
// within 20 s, and the final median (0.45 m) is near its 0.5 m bound.
// On the world with its fire's defaults checked against published figures
// (required rate 4 L/(m2 min), reheat_s 900 s; docs/simulator.md), the
// harness counting water on a fire's area as on target and the radius's
// localisation tolerance (branch converge2, 2026-12-24): 0.85, 20.6 s,
// 24.2 s, 0.68 m, 1.96 m, 8.2 s (17 of 20 out; the 3 not put out are 54 to
// 64 m out in gusts of 2.2 to 2.7 m/s). The final median rose: the fires put
// out now include the large ones, whose water the front keeps on their rim,
// off their centre on purpose.
// With gusts that follow the mean wind (turbulence intensity 0.1 to 0.4
// times its speed, at least 0.3 to 0.6 m/s in light air; sources in
// docs/simulator.md) and a sweep's landing error taken as its aim's (each
// landing less the pattern's offset it was aimed with), branch campaign,
// 2026-12-24: 1.0, 20.7 s, 25.4 s, 0.48 m, 1.33 m, 5.8 s (20 of 20 out).
// The bounds are these figures with a small margin (the share less one
// trial); the campaign is deterministic for a given build.
constexpr double kMinExtinguishedFraction = 0.95;
constexpr double kMaxOnTargetMedianS = 21.5;
constexpr double kMaxOnTargetP90S = 27.0;
constexpr double kMaxFinalErrorMedianM = 0.6;
constexpr double kMaxFinalErrorP90M = 1.6;
constexpr double kMaxOffTargetMedianS = 7.0;

TEST(CampaignFigures, TwentyTrialsOfTheDefaultDistributions) {
  const ProcessResult result = run_process(
      {built_executable("firetrack-campaign"), "--trials", "20", "--seed", "1", "--jobs", "2",
       "--json", "--config", (kSource / "config" / "sim.toml").string()});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const nlohmann::json printed = nlohmann::json::parse(result.standard_output);
  const nlohmann::json& summary = printed.at("summary");
  std::cout << summary.dump(2) << "\n";
  EXPECT_EQ(summary.at("trials"), 20);
  // Every trial ran to its report.
  EXPECT_EQ(summary.at("failures").at("crashed"), 0);
  EXPECT_EQ(summary.at("failures").at("hung"), 0);
  for (const nlohmann::json& trial : printed.at("trials")) {
    EXPECT_TRUE(trial.at("draw").at("fire").at("within_reach").get<bool>()) << trial.dump();
  }
  EXPECT_GE(summary.at("extinguished_fraction").get<double>(), kMinExtinguishedFraction);
  EXPECT_LE(summary.at("water_on_target_s_median").get<double>(), kMaxOnTargetMedianS);
  EXPECT_LE(summary.at("water_on_target_s_p90").get<double>(), kMaxOnTargetP90S);
  EXPECT_LE(summary.at("final_landing_error_m_median").get<double>(), kMaxFinalErrorMedianM);
  EXPECT_LE(summary.at("final_landing_error_m_p90").get<double>(), kMaxFinalErrorP90M);
  EXPECT_LE(summary.at("off_target_water_s_median").get<double>(), kMaxOffTargetMedianS);
}

}  // namespace
