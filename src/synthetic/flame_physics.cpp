// The fire's physics the renderers draw from: puffing, tilt, absorption and
// the puffs' 3-D layout (flame_physics.hpp; sources in docs/simulator.md).

#include "firetrack/synthetic/flame_physics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firetrack/synthetic/drawing.hpp"

namespace firetrack::synthetic {
namespace {

constexpr double kGravity = 9.81;
constexpr double kBurningRateKgPerM2S = 0.04;
constexpr double kAirDensityKgPerM3 = 1.2;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The continuous flame (below the necking) holds this many puffs; one more
// detaches above it once a cycle.
constexpr int kContinuousPuffs = 7;
// The flame's height swings by this share about its mean at the puffing
// frequency (pool fires' tips range from about half to one and a half
// times the mean height: Zukoski's intermittency), with a weaker second
// harmonic-like term, and a turbulent jitter at higher frequencies.
constexpr double kHeightSwing = 0.3;
constexpr double kSecondSwing = 0.1;
constexpr double kTurbulentSwing = 0.06;
// The necking: the column's radius narrows and bulges by this share as the
// vortex ring climbs, one wavelength over the continuous flame.
constexpr double kNeckingShare = 0.18;

}  // namespace

double puffing_frequency_hz(double diameter_m) {
  return 1.5 / std::sqrt(std::max(diameter_m, 0.05));
}

double flame_tilt_rad(double wind_speed_mps, double diameter_m) {
  const double d = std::max(diameter_m, 0.05);
  const double characteristic_mps =
      std::cbrt(kGravity * kBurningRateKgPerM2S * d / kAirDensityKgPerM3);
  const double u_star = std::abs(wind_speed_mps) / characteristic_mps;
  if (u_star <= 1.0) return 0.0;
  return std::acos(1.0 / std::sqrt(u_star));
}

double band_transmittance(double range_m) {
  return std::exp(-kBandExtinctionPerM * std::max(range_m, 0.0));
}

double band_radiance_share(double temperature_k) {
  // Planck's second radiation constant, um K, at the band's middle.
  constexpr double kC2 = 14388.0;
  constexpr double kWavelengthUm = 4.4;
  auto planck = [](double kelvin) { return 1.0 / std::expm1(kC2 / (kWavelengthUm * kelvin)); };
  if (!(temperature_k > 0.0)) return 0.0;
  return planck(temperature_k) / planck(kFlameTemperatureK);
}

FlameShape3d flame_shape_3d(const FireBody& fire, double time_s, std::uint64_t seed,
                            std::uint32_t index) {
  FlameShape3d shape;
  const double diameter = std::max(fire.diameter_m, 0.02);
  const double intensity = std::clamp(fire.intensity, 0.0, 1.0);
  shape.frequency_hz = puffing_frequency_hz(diameter);
  const double omega = kTwoPi * shape.frequency_hz;

  constexpr int kRingPoints = 24;
  shape.bed_ring_m.reserve(kRingPoints);
  for (int k = 0; k < kRingPoints; ++k) {
    const double angle = kTwoPi * k / kRingPoints;
    shape.bed_ring_m.emplace_back(fire.centre_m.x() + 0.5 * diameter * std::cos(angle),
                                  fire.centre_m.y() + 0.5 * diameter * std::sin(angle), 0.0);
  }
  if (intensity <= 0.0) return shape;

  // The fire's own phases, steady; this instant's turbulence.
  cv::RNG own = drawing::make_rng(seed, drawing::Stream::flame_static, index, 0x3D);
  const double phase = own.uniform(0.0, kTwoPi);
  const double second_phase = own.uniform(0.0, kTwoPi);
  const double turbulent_phase = own.uniform(0.0, kTwoPi);
  const auto frame_key = static_cast<std::uint64_t>(std::llround(time_s * 1000.0));
  cv::RNG now = drawing::make_rng(seed, drawing::Stream::flame_frame, index, frame_key ^ 0x3D00);

  // Turbulence: sines of incommensurate multiples of the puffing frequency.
  const double turbulence = std::sin(3.7 * omega * time_s + turbulent_phase) +
                            0.7 * std::sin(6.1 * omega * time_s + 2.0 * turbulent_phase) +
                            0.5 * now.gaussian(1.0);
  const double swing = kHeightSwing * std::sin(omega * time_s + phase) +
                       kSecondSwing * std::sin(2.3 * omega * time_s + second_phase) +
                       kTurbulentSwing * turbulence / 1.4;
  const double mean_height = std::max(fire.flame_height_m, 0.05) * intensity;
  shape.height_m = mean_height * std::max(0.3, 1.0 + swing);

  // The axis leans downwind by the tilt; its length is the flame's.
  const double wind = fire.wind_mps.norm();
  const double tilt = flame_tilt_rad(wind, diameter);
  const Eigen::Vector2d downwind =
      wind > 1e-9 ? Eigen::Vector2d(fire.wind_mps / wind) : Eigen::Vector2d::Zero();
  const Eigen::Vector3d axis(std::sin(tilt) * downwind.x(), std::sin(tilt) * downwind.y(),
                             std::cos(tilt));
  const Eigen::Vector3d base(fire.centre_m.x(), fire.centre_m.y(), 0.0);

  // The continuous flame: from the bed to 0.8 of the height, a cone
  // narrowing to a quarter of the base, necking as the ring climbs.
  const double continuous = 0.8 * shape.height_m;
  shape.puffs.reserve(kContinuousPuffs + 1);
  for (int k = 0; k < kContinuousPuffs; ++k) {
    const double s = (k + 0.5) / kContinuousPuffs;
    const double necking = 1.0 + kNeckingShare * std::sin(omega * time_s + phase - kTwoPi * s +
                                                          0.5 * now.gaussian(0.3));
    FlamePuff puff;
    puff.radius_m = 0.5 * diameter * (1.0 - 0.75 * s) * necking;
    // Along the axis, never below the ground: the lowest puff sits on the bed.
    const double along = std::max(s * continuous, puff.radius_m * axis.z());
    puff.centre_m = base + along * axis;
    puff.centre_m.z() = std::max(puff.centre_m.z(), 0.8 * puff.radius_m);
    puff.radiance = std::clamp((1.0 - 0.35 * s) * (1.0 + now.gaussian(0.05)), 0.0, 1.0);
    shape.puffs.push_back(puff);
  }
  // The intermittent zone: a puff released at the top once a cycle climbs
  // and burns out before the next.
  const double cycle = std::fmod(shape.frequency_hz * time_s + phase / kTwoPi, 1.0);
  FlamePuff top;
  top.radius_m = 0.5 * diameter * 0.3 * (1.0 - 0.7 * cycle);
  top.centre_m = base + (continuous + (0.15 + 0.5 * cycle) * mean_height) * axis;
  top.radiance = 0.6 * (1.0 - cycle);
  if (top.radiance > 0.05) shape.puffs.push_back(top);
  return shape;
}

}  // namespace firetrack::synthetic
