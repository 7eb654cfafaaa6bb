#include "steam_plume.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace firetrack::sim::physics {
namespace {

// The water boiled off is the lesser of the water on the flames and what
// the heat of the burning parts under it can boil:
// - heat: the burning parts give the water on them kHeatToWaterWPerM2 per
//   square metre wetted, scaled by the fire's intensity (it falls as the
//   water knocks the flames down). Chosen, not sourced: a quarter of the
//   order of 1 MW/m^2 that a free-burning wood fuel bed releases, the rest
//   going up with the flames and out as radiation;
// - the energy to heat water from 20 C and boil it: 2.64 MJ/kg (the figure
//   the fire's defaults take, docs/simulator.md).
constexpr double kHeatToWaterWPerM2 = 250e3;
constexpr double kBoilJPerKg = 2.64e6;
constexpr double kWaterKgPerL = 0.998;
// The visible plume is the steam that condenses into fog as it meets the
// cooler air, and the smoke the doused fire gives off with it (chosen: a
// quarter of the plume's extinction). The fog lasts while the air the plume
// has taken in is saturated: it is what the puff's water holds beyond what
// that air can take up as vapour, the saturation density of air at 20 C,
// 17.3 g/m^3, less what it holds already at a relative humidity of 60 %
// (chosen). A puff's air is its share of the plume: a stretch as long as
// the plume moves between two releases, as wide as the puff.
constexpr double kAirCanTakeKgPerM3 = 17.3e-3 * (1.0 - 0.6);
constexpr double kSmokeShare = 0.25;
// Fog droplets of about 5 um radius extinguish light with an efficiency of
// about 2 (geometric optics, large drops against the wavelength): a mass
// extinction of 3 Q / (4 rho r) = 300 m^2 per kg of condensed water.
constexpr double kMassExtinctionM2PerKg = 300.0;
// The warm plume rises (chosen: 1.5 m/s, a lukewarm plume a few metres
// across) and goes with the wind; it widens as it takes in air, its
// half-width growing by 6/5 alpha per metre travelled with the entrainment
// coefficient alpha = 0.1 of Morton, Taylor and Turner (Proc. R. Soc. A 234,
// 1956).
constexpr double kRiseMps = 1.5;
constexpr double kSpreadPerM = 0.12;
constexpr double kReleaseRadiusM = 0.3;
constexpr double kReleaseHeightM = 0.3;
// A puff this faint is no longer drawn.
constexpr double kFaintestDepth = 0.01;

double radius_of(double path_m) { return kReleaseRadiusM + kSpreadPerM * path_m; }

}  // namespace

double SteamPlume::steam_kg_per_s(const FireTruth& fire) {
  if (!fire.burning || !(fire.water_on_flames_lpm > 0.0)) return 0.0;
  const double water_kg_per_s = fire.water_on_flames_lpm * kWaterKgPerL / 60.0;
  const double boil_kg_per_s = kHeatToWaterWPerM2 * fire.wetted_burning_area_m2 *
                               std::clamp(fire.intensity, 0.0, 1.0) / kBoilJPerKg;
  return std::min(water_kg_per_s, boil_kg_per_s);
}

void SteamPlume::step(double dt_s, const std::vector<FireTruth>& fires,
                      const Eigen::Vector2d& wind_mps) {
  const Eigen::Vector3d velocity(wind_mps.x(), wind_mps.y(), kRiseMps);
  const double speed_mps = velocity.norm();
  const double spacing_m = speed_mps * kReleaseEveryS;
  for (Puff& puff : puffs_state_) {
    puff.centre_m += velocity * dt_s;
    puff.path_m += speed_mps * dt_s;
  }
  since_release_s_.resize(fires.size(), kReleaseEveryS);
  for (std::size_t index = 0; index < fires.size(); ++index) {
    const double rate_kg_per_s = steam_kg_per_s(fires[index]);
    if (!(rate_kg_per_s > 0.0)) {
      since_release_s_[index] = kReleaseEveryS;
      continue;
    }
    since_release_s_[index] += dt_s;
    if (since_release_s_[index] < kReleaseEveryS) continue;
    const Eigen::Vector2d at = fires[index].water_on_flames_m;
    puffs_state_.push_back({Eigen::Vector3d(at.x(), at.y(), kReleaseHeightM), 0.0,
                            rate_kg_per_s * since_release_s_[index], kSmokeShare});
    since_release_s_[index] = 0.0;
  }
  puffs_.clear();
  std::vector<Puff> kept;
  kept.reserve(puffs_state_.size());
  for (const Puff& puff : puffs_state_) {
    const double radius_m = radius_of(puff.path_m);
    const double cross_section_m2 = std::numbers::pi * radius_m * radius_m;
    const double fog_kg = puff.water_kg - kAirCanTakeKgPerM3 * cross_section_m2 * spacing_m;
    if (!(fog_kg > 0.0)) continue;  // all of it evaporated: gone
    // The fog over the puff's cross-section, the smoke adding its share.
    const double depth =
        kMassExtinctionM2PerKg * fog_kg / cross_section_m2 / (1.0 - puff.smoke_share);
    if (depth < kFaintestDepth) continue;
    kept.push_back(puff);
    puffs_.push_back({puff.centre_m, radius_m, depth, puff.smoke_share});
  }
  puffs_state_.swap(kept);
}

}  // namespace firetrack::sim::physics
