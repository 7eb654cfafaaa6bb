#pragma once
// The plume of steam and smoke that rises where the water falls on flames:
// puffs released from the water on each fire's burning parts, rising,
// carried downwind, spreading as they take in air, and fading as the air
// they take in evaporates their fog. How much comes off follows the
// water on the flames (the world's truth, FireTruth::water_on_flames_lpm),
// bounded by the heat the burning parts give it (docs/simulator.md gives
// the constants and why).

#include <Eigen/Core>
#include <vector>

#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::sim::physics {

class SteamPlume {
 public:
  // A puff leaves each fire this often while water falls on its flames.
  static constexpr double kReleaseEveryS = 0.2;

  // The steam coming off a fire now, kg/s.
  static double steam_kg_per_s(const FireTruth& fire);

  // One step of dt_s: the puffs move on, and each fire with
  // water on its flames releases more.
  void step(double dt_s, const std::vector<FireTruth>& fires, const Eigen::Vector2d& wind_mps);

  const std::vector<RenderedSteamPuff>& puffs() const { return puffs_; }

 private:
  struct Puff {
    Eigen::Vector3d centre_m;
    double path_m = 0.0;       // travelled since release
    double water_kg = 0.0;     // the steam released in it
    double smoke_share = 0.0;  // of its extinction
  };
  std::vector<Puff> puffs_state_;
  std::vector<RenderedSteamPuff> puffs_;
  std::vector<double> since_release_s_;  // per fire
};

}  // namespace firetrack::sim::physics
