#pragma once
// The median and percentiles of a sample, by one rule everywhere: linear
// interpolation between the two nearest ranks (rank = share * (n - 1), the
// rule numpy and R use by default), so that the median of an even count is
// the mean of the two middle values and percentile(v, 0.5) is median(v).
// No values, no answer: nullopt, for the caller to decide what that means.
// Values must not be NaN (they have no order).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace firetrack {

// Reorders `values` (a partial sort, linear time, no allocation), so that a
// caller with a scratch buffer pays nothing more. `share` is in [0, 1]: 0.5
// for the median, 0.99 for the 99th percentile; outside it (or NaN) is a
// programming error, thrown as std::invalid_argument.
template <typename T>
std::optional<double> percentile_in_place(std::span<T> values, double share) {
  if (!(share >= 0.0 && share <= 1.0)) {
    throw std::invalid_argument("percentile: the share " + std::to_string(share) +
                                " is not within [0, 1]");
  }
  if (values.empty()) return std::nullopt;
  const double rank = share * static_cast<double>(values.size() - 1);
  const auto lower = static_cast<std::size_t>(std::floor(rank));
  const double fraction = rank - static_cast<double>(lower);
  const auto lower_at = values.begin() + static_cast<std::ptrdiff_t>(lower);
  std::nth_element(values.begin(), lower_at, values.end());
  const auto low = static_cast<double>(*lower_at);
  if (fraction == 0.0 || lower + 1 == values.size()) return low;
  // After nth_element everything above `lower` is no smaller than it: the
  // next rank is the least of those.
  const auto high = static_cast<double>(*std::min_element(lower_at + 1, values.end()));
  return low + fraction * (high - low);
}

template <typename T>
std::optional<double> median_in_place(std::span<T> values) {
  return percentile_in_place(values, 0.5);
}

inline std::optional<double> percentile(std::vector<double> values, double share) {
  return percentile_in_place(std::span<double>(values), share);
}

inline std::optional<double> median(std::vector<double> values) {
  return median_in_place(std::span<double>(values));
}

}  // namespace firetrack
