#include "firetrack/geometry/aim_correction.hpp"

#include <cmath>

#include "firetrack/geometry/angles.hpp"

namespace firetrack::geometry {

std::string_view describe(CorrectionFailure failure) {
  switch (failure) {
    case CorrectionFailure::input_not_finite:
      return "the fire or landing point is not finite";
    case CorrectionFailure::slope_not_positive:
      return "the jet's range does not grow with elevation at this command";
  }
  return "unknown correction failure";
}

Expected<AimCorrection, CorrectionFailure> correction_from_ground_error(
    const Eigen::Vector2d& fire_m, const Eigen::Vector2d& landing_m, double range_slope_m_per_deg,
    double min_bearing_radius_m) {
  if (!fire_m.allFinite() || !landing_m.allFinite() || !std::isfinite(range_slope_m_per_deg)) {
    return unexpected(CorrectionFailure::input_not_finite);
  }
  if (!(range_slope_m_per_deg > 0.0)) return unexpected(CorrectionFailure::slope_not_positive);
  AimCorrection correction;
  const double fire_range_m = fire_m.norm();
  const double landing_range_m = landing_m.norm();
  if (fire_range_m >= min_bearing_radius_m && landing_range_m >= min_bearing_radius_m) {
    correction.delta_theta1_deg = wrap_degrees(degrees_from_radians(
        std::atan2(fire_m.y(), fire_m.x()) - std::atan2(landing_m.y(), landing_m.x())));
  }
  correction.delta_theta2_deg = (fire_range_m - landing_range_m) / range_slope_m_per_deg;
  return correction;
}

}  // namespace firetrack::geometry
