#pragma once
// The fires of the simulated world: each ignites at its start, burns as a
// grid of parts under the water (fire_cells.hpp), is out when no part burns,
// and may flare up again a while after.

#include <cstdint>
#include <optional>

#include "fire_cells.hpp"
#include "fire_water.hpp"
#include "firetrack/sim/scenario.hpp"
#include "firetrack/sim/scene_renderer.hpp"
#include "firetrack/sim/sim_world.hpp"

namespace firetrack::sim::physics {

// The scenario's [[fire]] as the model's parameters: the deprecated
// extinguish_dose_s, where given, in place of dose_l_per_m2.
FireParameters fire_parameters(const ScenarioFire& setup);

class Fire {
 public:
  explicit Fire(const ScenarioFire& setup);

  // One step of dt_s ending at t_s, with the water landing now.
  void step(double t_s, double dt_s, const WaterFootprint& water);

  const FireTruth& truth() const { return truth_; }
  const FireCells& cells() const { return cells_; }
  // What the camera sees of it: the flames over the parts still burning;
  // once out, the embers while they glow (intensity 0, residue_glow above
  // 0); nullopt when nothing shows.
  std::optional<RenderedFire> rendered(std::uint32_t index) const;

 private:
  void update_truth();

  ScenarioFire setup_;
  FireCells cells_;
  bool started_ = false;
  double now_s_ = 0.0;
  FireTruth truth_;
};

}  // namespace firetrack::sim::physics
