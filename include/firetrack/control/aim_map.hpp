#pragma once
// A per-site correction of the first shot, learned from every settled shot
// (docs/aim-map.md). The model's open-loop aim (eq 8 and 9) is off by what
// the model does not know about the site (the supply pressure, the nozzle's
// wear, a slope): the closed loop finds the correction each time, and the
// map keeps it, by bins of azimuth and ground range, for the next first
// shot there. Pure: the app stores it (app::AimMapStore).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "firetrack/control/control_config.hpp"
#include "firetrack/geometry/kinematics.hpp"

namespace firetrack::control {

// One bin: the learned joint correction and how many shots taught it.
struct AimMapBin {
  int azimuth_index = 0;  // floor(azimuth_deg / azimuth_bin_deg), azimuth in [-180, 180)
  int range_index = 0;    // floor(range_m / range_bin_m)
  double delta_theta1_deg = 0.0;
  double delta_theta2_deg = 0.0;
  int samples = 0;
};

class AimMap {
 public:
  // Throws std::invalid_argument on a bin size or bound that cannot work.
  explicit AimMap(const AimMapConfig& config = {});

  // A settled shot: `correction` (command minus the model's open-loop
  // command) put the water on `ground_m`. A running mean whose weight never
  // falls below 1 / max_weight_samples, so that the map follows a site
  // that changes.
  void learn(const Eigen::Vector2d& ground_m, const geometry::JointAngles& correction);

  // The correction to add to the model's aim at `ground_m`: the bins within
  // one bin of it interpolated (bilinear weights on the bins' centres, over
  // the bins with at least min_samples), scaled down where its size
  // (hypot of the two joints' corrections) exceeds max_correction_deg.
  // Zero where nothing was learned nearby or the map is disabled.
  geometry::JointAngles lookup(const Eigen::Vector2d& ground_m) const;

  // The centre of a bin on the ground.
  Eigen::Vector2d centre_m(const AimMapBin& bin) const;
  // Re-bases every bin on another model (docs/aim-map.md): each bin's
  // correction less `shift` at its centre; a bin where `shift` gives
  // nothing is dropped. The samples stay.
  void rebase(
      const std::function<std::optional<geometry::JointAngles>(const Eigen::Vector2d&)>& shift);

  void reset() {
    bins_.clear();
    ++revision_;
  }
  bool empty() const { return bins_.empty(); }
  const AimMapConfig& config() const { return config_; }
  // Changes with every learn, reset and restore: what tells the app the
  // map needs saving, without comparing bins.
  std::uint64_t revision() const { return revision_; }

  // For storage: the bins, sorted by (azimuth_index, range_index).
  const std::vector<AimMapBin>& bins() const { return bins_; }
  // Replaces the bins (from storage); throws std::invalid_argument on a
  // duplicate bin, a negative range index, a sample count below 1 or a
  // correction that is not finite.
  void restore(std::vector<AimMapBin> bins);

 private:
  AimMapBin* find(int azimuth_index, int range_index);
  const AimMapBin* find(int azimuth_index, int range_index) const;

  AimMapConfig config_;
  std::vector<AimMapBin> bins_;
  std::uint64_t revision_ = 0;
};

}  // namespace firetrack::control
