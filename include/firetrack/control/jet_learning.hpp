#pragma once
// What the controller has learned about its real jet (docs/algorithms.md,
// "the jet fit"; docs/aim-map.md): every settled landing, of a test shot or
// in an incident, is a pair (command, where the water came down); from
// enough of them the jet's drag and exit speed coefficient are fitted
// (geometry::fit_jet), and that jet then gives the controller its flight
// times, its range slope, its reach and the elevation its first shots need.
// Until then, and where learning is disabled, the configured jet does.
// Pure: the app stores the pairs beside the aim map (app::AimMapStore).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "firetrack/control/control_config.hpp"
#include "firetrack/geometry/aim_solver.hpp"
#include "firetrack/geometry/ballistics.hpp"
#include "firetrack/geometry/jet_fit.hpp"

namespace firetrack::control {

class JetLearning {
 public:
  // `model`: the configured jet; `limits`: joint 2's, within which the
  // reach is taken.
  JetLearning(const JetLearningConfig& config, const geometry::JetBallistics& model,
              const geometry::AimLimits& limits);
  JetLearning(const JetLearning& other);
  JetLearning& operator=(const JetLearning& other);
  ~JetLearning();

  // A settled landing at `command`. Refused (false, nothing kept) where
  // learning is disabled, the pair is not finite or no jet within the
  // bounds could have put the water there at that command (a detection
  // that is not this jet's water). Otherwise kept (the newest max_shots)
  // and, from min_shots on, the jet fitted again; true when the jet in use
  // changed.
  bool learn(const geometry::JointAngles& command, const Eigen::Vector2d& landing_m);

  // The jet in use: the fitted one, or the configured one before a fit.
  const geometry::JetBallistics& jet() const;
  const geometry::JetRangeTable& range_table() const;
  const geometry::JetRangeTable& model_range_table() const { return *model_table_; }
  bool fitted() const { return fit_.has_value(); }
  const std::optional<geometry::JetFit>& fit() const { return fit_; }
  // The pairs the fit is over, oldest first.
  const std::vector<geometry::JetShot>& shots() const { return shots_; }
  // The farthest the jet in use lands within joint 2's limits, m.
  double reach_m() const { return range_table().reach_m(); }

  // The joint 2 command the jet in use needs to land at `range_m`, minus
  // the one the configured jet needs: what eq 9's compensation (fitted to
  // the configured jet) lacks for the real one. Zero before a fit; empty
  // beyond the reach of either jet.
  std::optional<double> elevation_correction_deg(double range_m) const;

  // Replaces the pairs (from storage) and fits them; pairs that are not
  // finite are dropped. Does not count as learning for revision().
  void restore(std::vector<geometry::JetShot> shots);
  void reset();
  // Changes with every pair kept, restore and reset.
  std::uint64_t revision() const { return revision_; }
  const JetLearningConfig& config() const { return config_; }

 private:
  void refit();

  JetLearningConfig config_;
  const geometry::JetBallistics* model_;
  geometry::AimLimits limits_;
  std::shared_ptr<const geometry::JetRangeTable> model_table_;
  std::vector<geometry::JetShot> shots_;
  std::optional<geometry::JetFit> fit_;
  std::unique_ptr<geometry::JetBallistics> fitted_jet_;
  std::unique_ptr<geometry::JetRangeTable> fitted_table_;
  // The range at a command of the weakest and the strongest jet within the
  // bounds: a landing outside them is no jet's the fit may learn.
  std::unique_ptr<geometry::JetBallistics> weakest_;
  std::unique_ptr<geometry::JetBallistics> strongest_;
  std::uint64_t revision_ = 0;
};

}  // namespace firetrack::control
