#pragma once
// Angle helpers. Interfaces carry degrees (named *_deg); the maths inside
// works in radians.

#include <cmath>
#include <numbers>

namespace firetrack::geometry {

constexpr double radians_from_degrees(double angle_deg) {
  return angle_deg * std::numbers::pi / 180.0;
}
constexpr double degrees_from_radians(double angle_rad) {
  return angle_rad * 180.0 / std::numbers::pi;
}

// Wraps an angle into (-180, 180].
inline double wrap_degrees(double angle_deg) {
  double wrapped = std::remainder(angle_deg, 360.0);
  if (wrapped <= -180.0) wrapped += 360.0;
  return wrapped;
}

}  // namespace firetrack::geometry
