#include "fire.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace firetrack::sim::physics {
namespace {

// Water knocks the flames down before it puts them out: at most by this share.
constexpr double kMaxKnockdown = 0.6;
// Embers dimmer than this share of the flames' radiance are not drawn.
constexpr double kFaintestResidue = 0.005;

}  // namespace

FireParameters fire_parameters(const ScenarioFire& setup) {
  FireParameters parameters;
  parameters.centre_m = {setup.x_m, setup.y_m};
  parameters.diameter_m = setup.diameter_m;
  parameters.max_diameter_m = setup.max_diameter_m.value_or(2.0 * setup.diameter_m);
  parameters.growth_mps = setup.growth_mps;
  parameters.required_rate_lpm_per_m2 = setup.required_rate_lpm_per_m2;
  parameters.dose_is_seconds = setup.extinguish_dose_s.has_value();
  parameters.dose = setup.extinguish_dose_s.value_or(setup.dose_l_per_m2);
  parameters.reheat_s = setup.reheat_s;
  return parameters;
}

Fire::Fire(const ScenarioFire& setup) : setup_(setup), cells_(fire_parameters(setup)) {
  truth_.ground_m = {setup.x_m, setup.y_m};
  truth_.diameter_m = setup.diameter_m;
}

void Fire::step(double t_s, double dt_s, const WaterFootprint& water) {
  now_s_ = t_s;
  if (!started_ && t_s >= setup_.start_s) {
    started_ = true;
    cells_.ignite();
  } else if (truth_.out_at_s && setup_.reignite_after_s &&
             t_s >= *truth_.out_at_s + *setup_.reignite_after_s) {
    cells_.ignite();
    truth_.out_at_s.reset();
  } else if (cells_.burning()) {
    cells_.step(dt_s, water);
    if (!cells_.burning()) truth_.out_at_s = t_s;
  }
  update_truth();
}

void Fire::update_truth() {
  truth_.burning = cells_.burning();
  truth_.diameter_m = started_ ? cells_.front_diameter_m() : setup_.diameter_m;
  truth_.burning_area_m2 = cells_.burning_area_m2();
  truth_.wetted_fraction = truth_.burning ? cells_.wetted_fraction() : 0.0;
  truth_.out_fraction = started_ ? cells_.out_fraction() : 0.0;
  truth_.intensity = truth_.burning ? 1.0 - kMaxKnockdown * cells_.knockdown() : 0.0;
  truth_.water_on_flames_lpm = truth_.burning ? cells_.water_on_flames_lpm() : 0.0;
  truth_.wetted_burning_area_m2 = truth_.burning ? cells_.wetted_burning_area_m2() : 0.0;
  truth_.water_on_flames_m = cells_.water_on_flames_m();
}

std::optional<RenderedFire> Fire::rendered(std::uint32_t index) const {
  if (!truth_.burning) {
    if (!truth_.out_at_s || !(setup_.residue_glow > 0.0)) return std::nullopt;
    const double cooled_s = std::max(0.0, now_s_ - *truth_.out_at_s);
    const double glow = setup_.residue_glow * std::exp(-cooled_s / setup_.residue_cooling_s);
    if (glow < kFaintestResidue) return std::nullopt;
    RenderedFire residue;
    residue.ground_m = truth_.ground_m;
    residue.diameter_m = 0.0;
    residue.intensity = 0.0;
    residue.index = index;
    residue.residue_glow = glow;
    residue.burnt_diameter_m = truth_.diameter_m;
    return residue;
  }
  RenderedFire rendered;
  rendered.ground_m = cells_.burning_centroid_m();
  rendered.diameter_m = std::sqrt(4.0 * truth_.burning_area_m2 / std::numbers::pi);
  rendered.flame_height_m = setup_.flame_height_m;
  rendered.intensity = truth_.intensity;
  rendered.index = index;
  return rendered;
}

}  // namespace firetrack::sim::physics
