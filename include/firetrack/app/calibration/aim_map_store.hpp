#pragma once
// The site's aim map and learned jet on disk (docs/aim-map.md): one JSON
// file, replaced atomically (a temporary file in the same folder, fsynced,
// renamed over the old one, the folder fsynced), so that a power cut leaves
// the old map or the new one, never half of one, and the bins never apart
// from the jet they are relative to.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "firetrack/control/aim_map.hpp"
#include "firetrack/control/jet_learning.hpp"
#include "firetrack/geometry/jet_fit.hpp"

namespace firetrack::app {

// The learned jet as stored: the pairs it was fitted to, and what the fit
// gave when saved (absent before a fit).
struct StoredJet {
  std::vector<geometry::JetShot> shots;
  std::optional<double> drag_per_m;
  std::optional<double> nozzle_velocity_coefficient;
};

StoredJet stored_jet(const control::JetLearning& jet);

// The eq 9 compensation the bins were learned with: each bin is what the aim
// lacked beside it, so under another compensation (a new fit-compensation
// fragment) the same bin would count the old error again.
struct StoredCompensation {
  std::vector<double> breakpoints_deg;
  std::vector<double> slopes;
};

struct LoadedAimMap {
  control::AimMap map;
  StoredJet jet;  // no pairs in a version 1 file
  // Why the stored map was not used (corrupt, another bin size): the map
  // is then empty and the controller aims by the model alone.
  std::optional<std::string> warning;
};

class AimMapStore {
 public:
  // compensation: the configuration's, written with the bins and checked
  // against a file's at load; none: neither written nor checked.
  AimMapStore(std::filesystem::path path, const control::AimMapConfig& config,
              std::optional<StoredCompensation> compensation = std::nullopt);

  // A missing file is an empty map; a file that cannot be read or used is
  // an empty map and a warning. Bins learned with another compensation than
  // this store's are not used either (a warning says so), while the jet's
  // pairs, which do not depend on it, are kept. Never throws.
  LoadedAimMap load() const;
  // Makes the file's folder where missing. Throws std::runtime_error
  // naming the path and the failing step.
  void save(const control::AimMap& map, const StoredJet& jet = {}) const;
  // Forgets what was learned: removes the file. False where there was no
  // file to remove (absent already is fine).
  bool reset() const;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  control::AimMapConfig config_;
  std::optional<StoredCompensation> compensation_;
};

}  // namespace firetrack::app
