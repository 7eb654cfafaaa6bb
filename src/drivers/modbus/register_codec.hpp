#pragma once
// Values as they travel in 16-bit registers: signed 32-bit positions in
// either word order, unsigned speeds of one or two words, status bits, and
// the scaling between drive units and the joint's degrees.

#include <array>
#include <cstdint>
#include <vector>

#include "firetrack/drivers/modbus/modbus_config.hpp"

namespace firetrack::drivers::modbus_detail {

std::array<std::uint16_t, 2> encode_int32(std::int32_t value, WordOrder order);
std::int32_t decode_int32(std::uint16_t first, std::uint16_t second, WordOrder order);

// An unsigned value in `words` registers (1 or 2), saturated at the largest
// the registers hold.
std::vector<std::uint16_t> encode_unsigned(std::uint64_t value, int words, WordOrder order);

// Degrees to counts, rounded and saturated to the 32-bit range.
std::int32_t degrees_to_counts(double position_deg, double counts_per_deg);
double counts_to_degrees(std::int32_t counts, double counts_per_deg);
// |speed| in drive units, rounded, saturated at what `words` registers hold.
std::uint64_t speed_to_units(double speed_dps, double units_per_dps, int words);

inline bool bit_set(std::uint16_t word, int bit) { return ((word >> bit) & 1U) != 0; }

}  // namespace firetrack::drivers::modbus_detail
