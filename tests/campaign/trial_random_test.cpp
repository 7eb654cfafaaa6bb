// The campaign's random numbers: a trial's seed depends only on the
// campaign's seed and its index, seeds fit a scenario (below 2^63), streams
// repeat exactly and stay in [0, 1), and each parameter's stream is its own.

#include "firetrack/campaign/trial_random.hpp"

#include <gtest/gtest.h>

#include <set>

namespace {

using firetrack::campaign::trial_seed;
using firetrack::campaign::UnitRandom;

TEST(TrialRandom, ATrialsSeedDependsOnlyOnTheCampaignsSeedAndItsIndex) {
  EXPECT_EQ(trial_seed(1, 7), trial_seed(1, 7));
  std::set<std::uint64_t> seeds;
  for (std::size_t index = 0; index < 1000; ++index) {
    const std::uint64_t seed = trial_seed(1, index);
    EXPECT_LT(seed, 1ULL << 63) << index;
    seeds.insert(seed);
  }
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_NE(trial_seed(1, 0), trial_seed(2, 0));
  // Neighbouring campaigns do not share trials one index apart.
  EXPECT_NE(trial_seed(1, 1), trial_seed(2, 0));
}

TEST(TrialRandom, AStreamRepeatsAndStaysWithinTheUnitInterval) {
  UnitRandom first(trial_seed(5, 3), "water.drag_per_m");
  UnitRandom second(trial_seed(5, 3), "water.drag_per_m");
  double low = 1.0;
  double high = 0.0;
  double sum = 0.0;
  constexpr int kCount = 20000;
  for (int i = 0; i < kCount; ++i) {
    const double value = first.next();
    ASSERT_EQ(value, second.next()) << i;
    ASSERT_GE(value, 0.0);
    ASSERT_LT(value, 1.0);
    low = std::min(low, value);
    high = std::max(high, value);
    sum += value;
  }
  // Uniform: it spans the interval, its mean near a half (sigma 0.002).
  EXPECT_LT(low, 0.001);
  EXPECT_GT(high, 0.999);
  EXPECT_NEAR(sum / kCount, 0.5, 0.01);
}

TEST(TrialRandom, EachParameterHasItsOwnStream) {
  const std::uint64_t seed = trial_seed(1, 0);
  UnitRandom drag(seed, "water.drag_per_m");
  UnitRandom pressure(seed, "water.pressure_mpa");
  int same = 0;
  for (int i = 0; i < 100; ++i) same += drag.next() == pressure.next() ? 1 : 0;
  EXPECT_EQ(same, 0);
}

}  // namespace
