// firetrack-detect flames on a drawn set: the score adds up, is the same for
// the same seed, and stays within loose bounds of what the flame detector,
// its tracker and the flame-base estimate reach today on IR sequences the
// simulator drew (docs/vision.md, "Flames": the 300-sequence run).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_process.hpp"

namespace {

using firetrack::testing_support::built_executable;
using firetrack::testing_support::run_process;
using nlohmann::json;

json evaluate(int sequences, int seed) {
  const auto result =
      run_process({built_executable("firetrack-detect"), "flames", "--sequences",
                   std::to_string(sequences), "--seed", std::to_string(seed), "--json"});
  EXPECT_EQ(result.exit_status, 0) << result.standard_error;
  return json::parse(result.standard_output);
}

constexpr int kSequences = 120;

TEST(DetectFlames, FiresConfirmedAndLocatedDistractorsNotWithinLooseBounds) {
  const json out = evaluate(kSequences, 1);
  ASSERT_EQ(out["per_sequence"].size(), static_cast<std::size_t>(kSequences));
  const json& fires = out["summary"]["fire_sequences"];
  const json& others = out["summary"]["distractor_only_sequences"];
  EXPECT_EQ(fires["sequences"].get<int>() + others["sequences"].get<int>(), kSequences);
  // Both kinds drawn, fires at every range.
  EXPECT_GE(fires["sequences"].get<int>(), 50);
  EXPECT_GE(others["sequences"].get<int>(), 30);
  for (const json& bin : fires["by_range"]) EXPECT_GE(bin["fires"].get<int>(), 5) << bin.dump();
  int confirmed = 0;
  for (const json& sequence : out["per_sequence"]) {
    if (sequence["fire"].get<bool>() && sequence["confirmed"].get<bool>()) {
      ASSERT_TRUE(sequence.contains("error_m"));
      ++confirmed;
    }
  }
  EXPECT_EQ(confirmed, fires["confirmed"].get<int>());
  // Loose bounds beyond today's figures on this set (docs/vision.md).
  // Measured: 79 of 79 fires confirmed, median error 0.10 m, p90 0.31 m,
  // p90 5 frames to confirm, no distractor-only sequence confirmed.
  EXPECT_GE(fires["confirmed_rate"].get<double>(), 0.95);
  for (const json& bin : fires["by_range"]) {
    EXPECT_GE(bin["confirmed_rate"].get<double>(), 0.9) << bin.dump();
  }
  EXPECT_LE(fires["error_m"]["median"].get<double>(), 0.25);
  EXPECT_LE(fires["error_m"]["p90"].get<double>(), 0.55);
  EXPECT_LE(fires["frames_to_confirm"]["p90"].get<double>(), 7.0);
  EXPECT_LE(others["with_a_false_confirmation"].get<int>(), 2);
}

TEST(DetectFlames, TheSameSeedDrawsTheSameSequencesAndAnotherDoesNot) {
  const json first = evaluate(3, 11);
  const json again = evaluate(3, 11);
  const json other = evaluate(3, 12);
  EXPECT_EQ(first["per_sequence"], again["per_sequence"]);
  EXPECT_NE(first["per_sequence"], other["per_sequence"]);
}

}  // namespace
