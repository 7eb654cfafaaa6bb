// The median and percentiles: one rule (linear interpolation between the
// nearest ranks), nullopt for no values, and the in-place form on any
// arithmetic element type.

#include "firetrack/common/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace firetrack {
namespace {

TEST(Median, OfNoValuesIsNone) {
  EXPECT_FALSE(median({}).has_value());
  std::vector<std::uint8_t> none;
  EXPECT_FALSE(median_in_place(std::span<std::uint8_t>(none)).has_value());
}

TEST(Median, OfAnOddCountIsTheMiddleValue) {
  EXPECT_DOUBLE_EQ(median({7.0}).value(), 7.0);
  EXPECT_DOUBLE_EQ(median({5.0, 1.0, 3.0}).value(), 3.0);
  EXPECT_DOUBLE_EQ(median({9.0, -2.0, 4.0, 4.0, 100.0}).value(), 4.0);
}

TEST(Median, OfAnEvenCountIsTheMeanOfTheTwoMiddleValues) {
  EXPECT_DOUBLE_EQ(median({4.0, 1.0}).value(), 2.5);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}).value(), 2.5);
  EXPECT_DOUBLE_EQ(median({1.0, 1.0, 1.0, 5.0}).value(), 1.0);
  EXPECT_DOUBLE_EQ(median({-1.0, 10.0, 0.0, 6.0, 2.0, 3.0}).value(), 2.5);
}

TEST(Median, InPlaceWorksOnIntegersWithoutTruncating) {
  std::vector<std::uint8_t> grey{200, 10, 31, 30};
  EXPECT_DOUBLE_EQ(median_in_place(std::span<std::uint8_t>(grey)).value(), 30.5);
  std::vector<int> odd{3, -8, 12};
  EXPECT_DOUBLE_EQ(median_in_place(std::span<int>(odd)).value(), 3.0);
}

TEST(Percentile, EndsAreTheSmallestAndLargestValue) {
  const std::vector<double> values{3.0, -4.0, 8.0, 0.5};
  EXPECT_DOUBLE_EQ(percentile(values, 0.0).value(), -4.0);
  EXPECT_DOUBLE_EQ(percentile(values, 1.0).value(), 8.0);
  EXPECT_DOUBLE_EQ(percentile({2.0}, 0.99).value(), 2.0);
}

TEST(Percentile, InterpolatesBetweenTheNearestRanks) {
  EXPECT_DOUBLE_EQ(percentile({20.0, 10.0}, 0.25).value(), 12.5);
  std::vector<double> one_to_hundred;
  for (int value = 100; value >= 1; --value) one_to_hundred.push_back(value);
  // rank 0.99 * 99 = 98.01: between 99 and 100.
  EXPECT_NEAR(percentile(one_to_hundred, 0.99).value(), 99.01, 1e-9);
  EXPECT_DOUBLE_EQ(percentile(one_to_hundred, 0.5).value(), 50.5);
  EXPECT_FALSE(percentile({}, 0.99).has_value());
}

TEST(Percentile, MatchesAFullSortOnRandomSamples) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> value(-50.0, 50.0);
  for (std::size_t count = 1; count <= 40; ++count) {
    std::vector<double> values(count);
    for (double& v : values) v = value(random);
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    for (const double share : {0.0, 0.1, 0.5, 0.9, 0.99, 1.0}) {
      const double rank = share * static_cast<double>(count - 1);
      const auto low = static_cast<std::size_t>(std::floor(rank));
      const std::size_t high = std::min(low + 1, count - 1);
      const double expected =
          sorted[low] + (rank - std::floor(rank)) * (sorted[high] - sorted[low]);
      EXPECT_NEAR(percentile(values, share).value(), expected, 1e-12)
          << count << " values, share " << share;
    }
  }
}

TEST(Percentile, AShareOutsideZeroToOneIsRefused) {
  EXPECT_THROW(percentile({1.0, 2.0}, -0.01), std::invalid_argument);
  EXPECT_THROW(percentile({1.0, 2.0}, 1.5), std::invalid_argument);
  EXPECT_THROW(percentile({1.0, 2.0}, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(percentile({}, 2.0), std::invalid_argument);  // refused before looking
}

}  // namespace
}  // namespace firetrack
