// The fire under the water: it goes out only when every part of its area
// has held the dose, delivered at the required rate or more; a part the
// water leaves dries and, next to flames, burns again; the burning area
// grows while it burns.

#include "physics/fire.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace firetrack::sim::physics {
namespace {

constexpr double kStepS = 0.02;

// A pan of 1 m that does not grow, put out by 30 L/m^2 at 10 L/(m^2 min) or more.
ScenarioFire pan() {
  ScenarioFire fire;
  fire.x_m = 20.0;
  fire.y_m = 10.0;
  fire.diameter_m = 1.0;
  fire.max_diameter_m = 1.0;
  fire.growth_mps = 0.0;
  fire.required_rate_lpm_per_m2 = 10.0;
  fire.dose_l_per_m2 = 30.0;
  fire.reheat_s = 20.0;
  return fire;
}

// A disc of water `radius_m` round `centre_m` delivering `rate` L/(m^2 min).
WaterFootprint water_at(const Eigen::Vector2d& centre_m, double radius_m, double rate) {
  WaterFootprint water;
  water.landing = true;
  water.centre_m = centre_m;
  water.radius_m = radius_m;
  water.flow_lpm = rate * std::numbers::pi * radius_m * radius_m;
  return water;
}

const WaterFootprint kDry{};

// Steps the fire from t0_s for duration_s under `water`; returns the end time.
double run(Fire& fire, double t0_s, double duration_s, const WaterFootprint& water) {
  const int steps = static_cast<int>(std::lround(duration_s / kStepS));
  double t_s = t0_s;
  for (int i = 0; i < steps; ++i) {
    t_s += kStepS;
    fire.step(t_s, kStepS, water);
  }
  return t_s;
}

TEST(FireWater, TheRateIsTheFlowOverTheDiscAndNothingOutsideIt) {
  const WaterFootprint water = water_at({5.0, 0.0}, 2.0, 40.0);
  EXPECT_NEAR(application_rate_lpm_per_m2(water, {5.0, 0.0}), 40.0, 1e-9);
  EXPECT_NEAR(application_rate_lpm_per_m2(water, {6.9, 0.0}), 40.0, 1e-9);
  EXPECT_EQ(application_rate_lpm_per_m2(water, {7.1, 0.0}), 0.0);
  WaterFootprint closed = water;
  closed.landing = false;
  EXPECT_EQ(application_rate_lpm_per_m2(closed, {5.0, 0.0}), 0.0);
}

TEST(FireWater, TheFootprintCarriesTheLandingWatersFlow) {
  WaterTruth truth;
  truth.landing = true;
  truth.landing_m = {30.0, 4.0};
  truth.splash_radius_m = 1.0;
  truth.pressure_mpa = 0.0;  // the valve has closed; the water in the air still lands
  truth.landing_flow_lpm = 1500.0;
  const WaterFootprint footprint = footprint_of(truth);
  EXPECT_TRUE(footprint.landing);
  EXPECT_EQ(footprint.centre_m, truth.landing_m);
  EXPECT_EQ(footprint.flow_lpm, 1500.0);
  EXPECT_NEAR(application_rate_lpm_per_m2(footprint, {30.0, 4.0}), 1500.0 / std::numbers::pi, 1e-9);
}

TEST(Fire, GoesOutWhenItsWholeAreaHeldTheDoseAndNotBefore) {
  Fire fire(pan());
  double t_s = run(fire, 0.0, 1.0, kDry);
  ASSERT_TRUE(fire.truth().burning);
  EXPECT_NEAR(fire.truth().burning_area_m2, std::numbers::pi * 0.25, 0.1);
  // 60 L/(m^2 min) over the whole pan: 30 L/m^2 in 30 s.
  const WaterFootprint water = water_at({20.0, 10.0}, 2.0, 60.0);
  t_s = run(fire, t_s, 29.5, water);
  EXPECT_TRUE(fire.truth().burning);
  EXPECT_NEAR(fire.truth().wetted_fraction, 1.0, 1e-9);
  EXPECT_LT(fire.truth().intensity, 0.5) << "the water knocks the flames down first";
  t_s = run(fire, t_s, 1.0, water);
  EXPECT_FALSE(fire.truth().burning);
  ASSERT_TRUE(fire.truth().out_at_s);
  EXPECT_NEAR(*fire.truth().out_at_s, 31.0, 0.1);
  EXPECT_EQ(fire.truth().intensity, 0.0);
  EXPECT_FALSE(fire.rendered(0));
}

TEST(Fire, AFireHalfCoveredDoesNotGoOut) {
  Fire fire(pan());
  // A splash whose edge runs through the pan's centre: the west half wet.
  const WaterFootprint water = water_at({17.0, 10.0}, 3.0, 120.0);
  run(fire, 0.0, 300.0, water);
  EXPECT_TRUE(fire.truth().burning);
  EXPECT_NEAR(fire.truth().out_fraction, 0.5, 0.1);
  EXPECT_NEAR(fire.truth().wetted_fraction, 0.5, 0.1);
  EXPECT_EQ(fire.cells().state_at({19.7, 10.0}), FireCells::State::out);
  EXPECT_EQ(fire.cells().state_at({20.3, 10.0}), FireCells::State::burning);
  // What the camera sees burning has moved onto the dry half.
  const auto rendered = fire.rendered(0);
  ASSERT_TRUE(rendered);
  EXPECT_GT(rendered->ground_m.x(), 20.15);
  EXPECT_LT(rendered->diameter_m, 0.8);
}

TEST(Fire, WaterBelowTheRequiredRateNeverPutsItOut) {
  Fire fire(pan());
  run(fire, 0.0, 600.0, water_at({20.0, 10.0}, 2.0, 9.0));
  EXPECT_TRUE(fire.truth().burning);
  EXPECT_EQ(fire.truth().out_fraction, 0.0);
  EXPECT_EQ(fire.truth().wetted_fraction, 0.0);
}

TEST(Fire, APartLeftDryNextToFlamesBurnsAgainAfterTheReheatingTime) {
  Fire fire(pan());
  // Put out the west half, then take the water away: its parts hold just
  // over the dose (30.2 L/m^2).
  double t_s = run(fire, 0.0, 30.2, water_at({17.0, 10.0}, 3.0, 60.0));
  ASSERT_NEAR(fire.truth().out_fraction, 0.5, 0.1);
  ASSERT_EQ(fire.cells().state_at({19.9, 10.0}), FireCells::State::out);
  // They dry to half the dose in reheat_s * ln(30.2 / 15) = 14.0 s.
  t_s = run(fire, t_s, 13.0, kDry);
  EXPECT_EQ(fire.cells().state_at({19.9, 10.0}), FireCells::State::out);
  t_s = run(fire, t_s, 2.0, kDry);
  EXPECT_EQ(fire.cells().state_at({19.9, 10.0}), FireCells::State::burning);
  // And from there, part by part, the whole pan again.
  run(fire, t_s, 10.0, kDry);
  EXPECT_EQ(fire.truth().out_fraction, 0.0);
  EXPECT_EQ(fire.cells().state_at({19.6, 10.0}), FireCells::State::burning);
}

TEST(Fire, APartOutWithNoFlamesLeftStaysOut) {
  Fire fire(pan());
  double t_s = run(fire, 0.0, 40.0, water_at({20.0, 10.0}, 2.0, 60.0));
  ASSERT_FALSE(fire.truth().burning);
  run(fire, t_s, 300.0, kDry);
  EXPECT_FALSE(fire.truth().burning) << "no reignite_after_s: nothing to re-heat it from";
}

TEST(Fire, TheBurningAreaGrowsAtItsRateUpToItsLargestDiameter) {
  ScenarioFire setup = pan();
  setup.diameter_m = 1.0;
  setup.max_diameter_m = 3.0;
  setup.growth_mps = 0.01;  // the radius: 0.6 m a minute
  Fire fire(setup);
  double t_s = run(fire, 0.0, 50.0, kDry);
  EXPECT_NEAR(fire.truth().diameter_m, 2.0, 0.05);
  EXPECT_NEAR(fire.truth().burning_area_m2, std::numbers::pi, 0.2);
  run(fire, t_s, 100.0, kDry);
  EXPECT_NEAR(fire.truth().diameter_m, 3.0, 1e-9);
  EXPECT_NEAR(fire.truth().burning_area_m2, std::numbers::pi * 2.25, 0.3);
}

TEST(Fire, TheFrontDoesNotCatchWhereTheWaterGotThereFirst) {
  ScenarioFire setup = pan();
  setup.max_diameter_m = 3.0;
  setup.growth_mps = 0.01;
  Fire fire(setup);
  // The ground east of the pan soaked while the pan itself burns on.
  const WaterFootprint east = water_at({21.25, 10.0}, 0.5, 60.0);
  run(fire, 0.0, 80.0, east);
  EXPECT_EQ(fire.cells().state_at({21.25, 10.0}), FireCells::State::out);
  EXPECT_EQ(fire.cells().state_at({18.75, 10.0}), FireCells::State::burning);
}

TEST(Fire, TheDeprecatedSecondsPutEachPartOutAfterThatLongAtTheRequiredRate) {
  ScenarioFire setup = pan();
  setup.extinguish_dose_s = 6.0;  // whatever the rate, as long as it is at least the required
  Fire fire(setup);
  double t_s = run(fire, 0.0, 5.9, water_at({20.0, 10.0}, 2.0, 500.0));
  EXPECT_TRUE(fire.truth().burning);
  run(fire, t_s, 0.2, water_at({20.0, 10.0}, 2.0, 11.0));
  EXPECT_FALSE(fire.truth().burning);
}

TEST(Fire, ItStartsAtItsStartAndFlaresUpAgainWhereConfigured) {
  ScenarioFire setup = pan();
  setup.start_s = 5.0;
  setup.reignite_after_s = 10.0;
  Fire fire(setup);
  double t_s = run(fire, 0.0, 4.9, kDry);
  EXPECT_FALSE(fire.truth().burning);
  EXPECT_FALSE(fire.truth().out_at_s);
  t_s = run(fire, t_s, 0.2, kDry);
  EXPECT_TRUE(fire.truth().burning);
  t_s = run(fire, t_s, 40.0, water_at({20.0, 10.0}, 2.0, 60.0));
  ASSERT_TRUE(fire.truth().out_at_s);
  const double out_s = *fire.truth().out_at_s;
  run(fire, t_s, out_s + 10.1 - t_s, kDry);
  EXPECT_TRUE(fire.truth().burning);
  EXPECT_FALSE(fire.truth().out_at_s);
  EXPECT_EQ(fire.truth().out_fraction, 0.0);
}

// The defaults (docs/simulator.md, the fire's sources): a pan goes out under
// water that comes and goes as long as its mean rate is above the critical
// flow density of the fire services' figures (3.5 to 4.0 L/(m^2 min)), and
// never below it, however long; water falling below the required rate
// does not count at all.
TEST(Fire, ByDefaultAPanGoesOutAboveTheCriticalFlowDensityAndNeverBelowIt) {
  ScenarioFire setup;
  setup.x_m = 20.0;
  setup.y_m = 10.0;
  setup.diameter_m = 1.0;
  setup.max_diameter_m = 1.0;
  setup.growth_mps = 0.0;
  // The jet passing over it: 1 s of 300 L/(m^2 min) every period_s.
  const WaterFootprint jet = water_at({20.0, 10.0}, 2.0, 300.0);
  const auto out_within = [&](double period_s, double duration_s) {
    Fire fire(setup);
    double t_s = run(fire, 0.0, 0.1, kDry);
    while (t_s < duration_s && fire.truth().burning) {
      t_s = run(fire, t_s, 1.0, jet);
      t_s = run(fire, t_s, period_s - 1.0, kDry);
    }
    return !fire.truth().burning;
  };
  EXPECT_TRUE(out_within(60.0, 1800.0));   // 5.0 L/(m^2 min) on average
  EXPECT_FALSE(out_within(90.0, 3600.0));  // 3.3 L/(m^2 min)
  // Steady water: 4.5 L/(m^2 min) counts and puts it out in about 13 min;
  // 3.5 never does.
  Fire above(setup);
  run(above, 0.0, 14.0 * 60.0, water_at({20.0, 10.0}, 2.0, 4.5));
  EXPECT_FALSE(above.truth().burning);
  Fire below(setup);
  run(below, 0.0, 30.0 * 60.0, water_at({20.0, 10.0}, 2.0, 3.5));
  EXPECT_TRUE(below.truth().burning);
  EXPECT_EQ(below.truth().wetted_fraction, 0.0);
}

}  // namespace
}  // namespace firetrack::sim::physics

namespace firetrack::sim::physics {
namespace {

// Hot residue: once out, the fire shows as embers over the area it
// reached, glowing at residue_glow and cooling with residue_cooling_s,
// with no flame (intensity 0, so no light and no flames drawn); without
// residue_glow nothing shows.
TEST(FireResidue, EmbersGlowOnceOutAndCoolWithTheirTimeConstant) {
  ScenarioFire setup;
  setup.x_m = 20.0;
  setup.y_m = 10.0;
  setup.diameter_m = 1.0;
  setup.max_diameter_m = 1.0;
  setup.growth_mps = 0.0;
  setup.required_rate_lpm_per_m2 = 10.0;
  setup.dose_l_per_m2 = 30.0;
  setup.residue_glow = 0.4;
  setup.residue_cooling_s = 10.0;
  Fire fire(setup);
  WaterFootprint water;
  water.landing = true;
  water.centre_m = {20.0, 10.0};
  water.radius_m = 2.0;
  water.flow_lpm = 60.0 * std::numbers::pi * 4.0;
  double t_s = 0.0;
  while (!fire.truth().out_at_s && t_s < 120.0) {
    t_s += 0.1;
    fire.step(t_s, 0.1, water);
    if (!fire.truth().out_at_s) {
      const auto burning = fire.rendered(0);
      ASSERT_TRUE(burning);
      EXPECT_GT(burning->intensity, 0.0);
      EXPECT_EQ(burning->residue_glow, 0.0);
    }
  }
  ASSERT_TRUE(fire.truth().out_at_s);
  const double out_s = *fire.truth().out_at_s;
  const auto just_out = fire.rendered(3);
  ASSERT_TRUE(just_out);
  EXPECT_EQ(just_out->intensity, 0.0);
  EXPECT_NEAR(just_out->residue_glow, 0.4, 1e-9);
  EXPECT_NEAR(just_out->burnt_diameter_m, 1.0, 0.05);
  EXPECT_EQ(just_out->index, 3U);
  const WaterFootprint dry{};
  for (double later = out_s; later < out_s + 10.0 - 1e-9;) {
    later += 0.1;
    fire.step(later, 0.1, dry);
  }
  const auto cooled = fire.rendered(3);
  ASSERT_TRUE(cooled);
  EXPECT_NEAR(cooled->residue_glow, 0.4 * std::exp(-1.0), 0.01);
  for (double later = out_s + 10.0; later < out_s + 60.0;) {
    later += 0.1;
    fire.step(later, 0.1, dry);
  }
  // 0.4 e^-6 is below the faintest drawn (0.005): nothing shows.
  EXPECT_FALSE(fire.rendered(3));

  setup.residue_glow = 0.0;
  Fire cold(setup);
  for (double t = 0.1; !cold.truth().out_at_s && t < 120.0; t += 0.1) cold.step(t, 0.1, water);
  ASSERT_TRUE(cold.truth().out_at_s);
  EXPECT_FALSE(cold.rendered(0));
}

}  // namespace
}  // namespace firetrack::sim::physics
