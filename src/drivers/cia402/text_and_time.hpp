#pragma once
// Small helpers the driver's files share: hexadecimal and millisecond text
// for messages.

#include <chrono>
#include <cstdio>
#include <string>

#include "firetrack/hal/clock.hpp"

namespace firetrack::drivers {

// "0x0237" for hex_text(0x237, 4).
inline std::string hex_text(unsigned value, int digits) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%0*X", digits, value);
  return text;
}

inline std::string ms_text(hal::Duration duration) {
  return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(duration).count()) +
         " ms";
}

}  // namespace firetrack::drivers
