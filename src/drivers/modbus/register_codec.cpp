#include "register_codec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace firetrack::drivers::modbus_detail {
namespace {

std::uint64_t largest_unsigned(int words) { return words >= 2 ? 0xFFFFFFFFULL : 0xFFFFULL; }

}  // namespace

std::array<std::uint16_t, 2> encode_int32(std::int32_t value, WordOrder order) {
  const auto bits = static_cast<std::uint32_t>(value);
  const auto high = static_cast<std::uint16_t>(bits >> 16);
  const auto low = static_cast<std::uint16_t>(bits & 0xFFFFU);
  if (order == WordOrder::high_first) return {high, low};
  return {low, high};
}

std::int32_t decode_int32(std::uint16_t first, std::uint16_t second, WordOrder order) {
  const std::uint16_t high = order == WordOrder::high_first ? first : second;
  const std::uint16_t low = order == WordOrder::high_first ? second : first;
  const std::uint32_t bits = (static_cast<std::uint32_t>(high) << 16) | low;
  return static_cast<std::int32_t>(bits);  // two's complement (C++20)
}

std::vector<std::uint16_t> encode_unsigned(std::uint64_t value, int words, WordOrder order) {
  const std::uint64_t saturated = std::min(value, largest_unsigned(words));
  if (words < 2) return {static_cast<std::uint16_t>(saturated)};
  const std::array<std::uint16_t, 2> pair =
      encode_int32(static_cast<std::int32_t>(static_cast<std::uint32_t>(saturated)), order);
  return {pair[0], pair[1]};
}

std::int32_t degrees_to_counts(double position_deg, double counts_per_deg) {
  const double counts = std::round(position_deg * counts_per_deg);
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  if (!(counts >= kMin)) return std::numeric_limits<std::int32_t>::min();  // also NaN
  if (counts > kMax) return std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(counts);
}

double counts_to_degrees(std::int32_t counts, double counts_per_deg) {
  return static_cast<double>(counts) / counts_per_deg;
}

std::uint64_t speed_to_units(double speed_dps, double units_per_dps, int words) {
  const double units = std::round(std::abs(speed_dps) * units_per_dps);
  if (!(units >= 0.0)) return 0;  // NaN
  const auto largest = static_cast<double>(largest_unsigned(words));
  if (units >= largest) return largest_unsigned(words);
  return static_cast<std::uint64_t>(units);
}

}  // namespace firetrack::drivers::modbus_detail
