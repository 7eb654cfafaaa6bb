#pragma once
// One trial's world, drawn from the distributions: a scenario for the
// simulated world, and what was drawn for it. A pure function of the
// distributions, the controller's configuration (what the factors multiply,
// the monitoring area), the campaign's seed and the trial's index, so that
// any trial re-runs alone.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "firetrack/app/config/config.hpp"
#include "firetrack/campaign/distributions.hpp"
#include "firetrack/sim/scenario.hpp"

namespace firetrack::campaign {

// One distribution's draw and the scenario key it set.
struct DrawnValue {
  std::string distribution;  // its key in the distributions file: "jet.drag_factor"
  double drawn = 0.0;        // in the distribution's unit
  std::string sets;          // the scenario key: "water.drag_per_m"
  bool applied = true;       // false: the world has no such key yet
};

// Where the fire was put: uniform over the monitoring area where the
// world's jet reaches.
struct DrawnFire {
  double azimuth_deg = 0.0;
  double range_m = 0.0;
  double reach_m = 0.0;      // the world's jet's reach in that direction, measured
  int attempts = 0;          // positions drawn until one lay within reach
  bool within_reach = true;  // false: no position did, the fire is at the reach's edge
};

struct TrialDraw {
  std::size_t index = 0;
  std::uint64_t seed = 0;  // the trial's, and its scenario's
  sim::Scenario scenario;
  std::vector<DrawnValue> values;
  DrawnFire fire;
};

TrialDraw draw_trial(const Distributions& distributions, const app::FiretrackConfig& config,
                     std::uint64_t campaign_seed, std::size_t index);

// The distributions drawn that the world cannot apply yet, as "distribution
// -> scenario key" (the same for every trial).
std::vector<std::string> not_yet_applied();

// {"index", "seed", "parameters": [each draw], "world": {what they set},
// "fire": {where it was put}}.
nlohmann::json to_json(const TrialDraw& draw);

}  // namespace firetrack::campaign
