#pragma once
// The closed loop's geometry: a ground-plane error between the fire and
// where the water lands, turned into joint corrections.

#include <Eigen/Core>
#include <string_view>

#include "firetrack/common/expected.hpp"

namespace firetrack::geometry {

struct AimCorrection {
  double delta_theta1_deg = 0.0;
  double delta_theta2_deg = 0.0;
};

enum class CorrectionFailure {
  input_not_finite,
  slope_not_positive,  // range does not grow with elevation here: no correction is safe
};

std::string_view describe(CorrectionFailure failure);

// Azimuth: the angle between the fire's and the landing point's bearings
// from the robot's axis, exact (not linearised). Elevation: the radial
// error divided by the local slope d(range)/d(theta2) in metres per degree,
// a Newton step on the jet's range. Within min_bearing_radius_m of the axis
// a bearing is meaningless and the azimuth correction is zero.
Expected<AimCorrection, CorrectionFailure> correction_from_ground_error(
    const Eigen::Vector2d& fire_m, const Eigen::Vector2d& landing_m, double range_slope_m_per_deg,
    double min_bearing_radius_m = 0.5);

}  // namespace firetrack::geometry
