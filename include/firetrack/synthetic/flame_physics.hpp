#pragma once
// What a real fire looks like in the 4.2-4.5 um band, as the renderers draw
// it (docs/simulator.md, "Flames in the IR band" gives the sources): the
// puffing frequency of a pool fire, the flame's tilt in the wind, the
// band's absorption along the line of sight, and the flame as a stack of
// 3-D puffs over the burning area. Nothing here knows the detector.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace firetrack::synthetic {

// The puffing (pulsation) frequency of a buoyant fire of base diameter D:
// f = 1.5 / sqrt(D) Hz (Cetegen and Ahmed 1993, Pagni 1990; D clamped to
// at least 0.05 m).
double puffing_frequency_hz(double diameter_m);

// The flame's tilt from the vertical in a wind, radians: the American Gas
// Association's correlation for pool fires, cos(tilt) = 1 / sqrt(u*) for
// u* = u / u_c > 1 (else upright), u_c = (g m'' D / rho_air)^(1/3), with a
// burning rate m'' of 0.04 kg/(m^2 s) and rho_air 1.2 kg/m^3.
double flame_tilt_rad(double wind_speed_mps, double diameter_m);

// The share of the flame's in-band radiance that crosses range_m of air:
// exp(-kBandExtinctionPerM * range), a band-averaged extinction (see
// docs/simulator.md for why 0.01 per metre).
inline constexpr double kBandExtinctionPerM = 0.01;
double band_transmittance(double range_m);

// A black body's radiance at 4.4 um (the band's middle) at temperature_k,
// as a share of the flame's: Planck's law against kFlameTemperatureK, the
// flames being taken as optically thick in the CO2 band.
inline constexpr double kFlameTemperatureK = 1300.0;
double band_radiance_share(double temperature_k);

// A fire as the renderers see it in the world frame (x, y on the ground, z up).
struct FireBody {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  // of the burning area
  double diameter_m = 0.5;
  double flame_height_m = 1.0;  // mean, at full intensity
  double intensity = 1.0;       // 0..1: scales height and radiance
  Eigen::Vector2d wind_mps = Eigen::Vector2d::Zero();
};

// One puff of flame: a ball of hot gas and its in-band radiance as a share
// of the flame's core (0..1).
struct FlamePuff {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  double radius_m = 0.1;
  double radiance = 1.0;
};

// The flame at time_s: the burning area's bed (a ring of ground points,
// radiance kBedRadiance) and a cone of puffs on the tilted axis, whose
// height and necking pulse at the puffing frequency with the fire's own
// phase (seed, index) and a turbulent jitter; the top puff detaches once
// a cycle (the intermittent zone).
struct FlameShape3d {
  std::vector<Eigen::Vector3d> bed_ring_m;  // the burning area's edge, z = 0
  std::vector<FlamePuff> puffs;             // bottom first
  double height_m = 0.0;                    // this instant's
  double frequency_hz = 0.0;
};
// The flame's base layer over the bed is flame, as bright as its core.
inline constexpr double kBedRadiance = 1.0;
FlameShape3d flame_shape_3d(const FireBody& fire, double time_s, std::uint64_t seed,
                            std::uint32_t index);

}  // namespace firetrack::synthetic
