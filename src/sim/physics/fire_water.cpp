#include "fire_water.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace firetrack::sim::physics {
namespace {

constexpr double kBoreM = 0.025;
constexpr double kDischargeCoefficient = 0.97;
constexpr double kWaterDensityKgPerM3 = 998.2;

}  // namespace

double nozzle_flow_lpm(double pressure_mpa) {
  const double area_m2 = 0.25 * std::numbers::pi * kBoreM * kBoreM;
  const double speed_mps =
      std::sqrt(2.0 * std::max(pressure_mpa, 0.0) * 1e6 / kWaterDensityKgPerM3);
  return kDischargeCoefficient * area_m2 * speed_mps * 1000.0 * 60.0;
}

WaterFootprint footprint_of(const WaterTruth& water) {
  WaterFootprint footprint;
  footprint.landing = water.landing;
  footprint.centre_m = water.landing_m;
  footprint.radius_m = water.splash_radius_m;
  footprint.flow_lpm = nozzle_flow_lpm(water.pressure_mpa);
  return footprint;
}

double application_rate_lpm_per_m2(const WaterFootprint& footprint,
                                   const Eigen::Vector2d& point_m) {
  if (!footprint.landing || !(footprint.radius_m > 0.0)) return 0.0;
  if ((point_m - footprint.centre_m).squaredNorm() > footprint.radius_m * footprint.radius_m) {
    return 0.0;
  }
  return footprint.flow_lpm / (std::numbers::pi * footprint.radius_m * footprint.radius_m);
}

}  // namespace firetrack::sim::physics
