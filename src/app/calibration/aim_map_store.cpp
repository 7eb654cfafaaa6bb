#include "firetrack/app/calibration/aim_map_store.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "firetrack/common/durable_file.hpp"

namespace firetrack::app {
namespace {

constexpr const char* kFormat = "firetrack-aim-map";
constexpr int kVersion = 3;
// Version 1 held the bins only: it still loads, with no learned jet.
// Version 2 did not name the compensation its bins were learned with: its
// bins are used under any.
constexpr int kOldestVersion = 1;

nlohmann::json to_json(const StoredJet& jet) {
  nlohmann::json shots = nlohmann::json::array();
  for (const geometry::JetShot& shot : jet.shots) {
    shots.push_back({{"theta1_deg", shot.command.theta1_deg},
                     {"theta2_deg", shot.command.theta2_deg},
                     {"x_m", shot.landing_m.x()},
                     {"y_m", shot.landing_m.y()}});
  }
  nlohmann::json fitted = nullptr;
  if (jet.drag_per_m && jet.nozzle_velocity_coefficient) {
    fitted = {{"drag_per_m", *jet.drag_per_m},
              {"nozzle_velocity_coefficient", *jet.nozzle_velocity_coefficient}};
  }
  return {{"shots", std::move(shots)}, {"fitted", std::move(fitted)}};
}

double finite_number(const nlohmann::json& json, const char* key, const std::string& where) {
  const double value = json.at(key).get<double>();
  if (!std::isfinite(value)) throw std::invalid_argument(where + ": " + key + " is not finite");
  return value;
}

StoredJet jet_from_json(const nlohmann::json& json) {
  StoredJet jet;
  std::size_t index = 0;
  for (const nlohmann::json& entry : json.at("shots")) {
    const std::string where = "jet shot " + std::to_string(++index);
    jet.shots.push_back(
        {{finite_number(entry, "theta1_deg", where), finite_number(entry, "theta2_deg", where)},
         {finite_number(entry, "x_m", where), finite_number(entry, "y_m", where)}});
  }
  const nlohmann::json& fitted = json.at("fitted");
  if (!fitted.is_null()) {
    jet.drag_per_m = finite_number(fitted, "drag_per_m", "the jet's fit");
    jet.nozzle_velocity_coefficient =
        finite_number(fitted, "nozzle_velocity_coefficient", "the jet's fit");
  }
  return jet;
}

std::vector<double> finite_numbers(const nlohmann::json& json, const char* key) {
  std::vector<double> values = json.at(key).get<std::vector<double>>();
  for (const double value : values) {
    if (!std::isfinite(value)) {
      throw std::invalid_argument(std::string("compensation: ") + key + " is not finite");
    }
  }
  return values;
}

bool same_values(const std::vector<double>& stored, const std::vector<double>& configured) {
  if (stored.size() != configured.size()) return false;
  for (std::size_t i = 0; i < stored.size(); ++i) {
    // The file holds what the configuration held, to JSON's round trip.
    if (std::abs(stored[i] - configured[i]) > 1e-9 * std::max(1.0, std::abs(configured[i]))) {
      return false;
    }
  }
  return true;
}

nlohmann::json to_json(const control::AimMap& map, const StoredJet& jet,
                       const std::optional<StoredCompensation>& compensation) {
  nlohmann::json bins = nlohmann::json::array();
  for (const control::AimMapBin& bin : map.bins()) {
    bins.push_back({{"azimuth_index", bin.azimuth_index},
                    {"range_index", bin.range_index},
                    {"delta_theta1_deg", bin.delta_theta1_deg},
                    {"delta_theta2_deg", bin.delta_theta2_deg},
                    {"samples", bin.samples}});
  }
  nlohmann::json json = {{"format", kFormat},
                         {"version", kVersion},
                         {"azimuth_bin_deg", map.config().azimuth_bin_deg},
                         {"range_bin_m", map.config().range_bin_m},
                         {"bins", std::move(bins)},
                         {"jet", to_json(jet)}};
  json["compensation"] = nullptr;
  if (compensation) {
    json["compensation"] = {{"breakpoints_deg", compensation->breakpoints_deg},
                            {"slopes", compensation->slopes}};
  }
  return json;
}

bool same_size(double stored, double configured) {
  return std::abs(stored - configured) <= 1e-9 * std::max(1.0, std::abs(configured));
}

// The map and jet a parsed file holds; throws std::exception with the reason.
LoadedAimMap from_json(const nlohmann::json& json, const control::AimMapConfig& config,
                       const std::optional<StoredCompensation>& compensation,
                       const std::filesystem::path& path) {
  if (!json.is_object() || json.value("format", std::string()) != kFormat) {
    throw std::invalid_argument("not an aim map (\"format\" is not \"firetrack-aim-map\")");
  }
  const int version = json.at("version").get<int>();
  if (version < kOldestVersion || version > kVersion) {
    throw std::invalid_argument("version " + json.at("version").dump() + " is not " +
                                std::to_string(kOldestVersion) + " to " + std::to_string(kVersion));
  }
  const double azimuth_bin_deg = json.at("azimuth_bin_deg").get<double>();
  const double range_bin_m = json.at("range_bin_m").get<double>();
  if (!same_size(azimuth_bin_deg, config.azimuth_bin_deg) ||
      !same_size(range_bin_m, config.range_bin_m)) {
    std::ostringstream reason;
    reason << "its bins (" << azimuth_bin_deg << " deg, " << range_bin_m
           << " m) are not the configured ones (" << config.azimuth_bin_deg << " deg, "
           << config.range_bin_m << " m)";
    throw std::invalid_argument(reason.str());
  }
  std::vector<control::AimMapBin> bins;
  for (const nlohmann::json& entry : json.at("bins")) {
    bins.push_back({entry.at("azimuth_index").get<int>(), entry.at("range_index").get<int>(),
                    entry.at("delta_theta1_deg").get<double>(),
                    entry.at("delta_theta2_deg").get<double>(), entry.at("samples").get<int>()});
  }
  LoadedAimMap loaded{control::AimMap(config), {}, std::nullopt};
  loaded.map.restore(std::move(bins));
  if (version >= 2) loaded.jet = jet_from_json(json.at("jet"));
  const nlohmann::json stored = version >= 3 ? json.at("compensation") : nlohmann::json();
  if (!stored.is_null() && compensation) {
    const std::vector<double> breakpoints_deg = finite_numbers(stored, "breakpoints_deg");
    const std::vector<double> slopes = finite_numbers(stored, "slopes");
    if (!loaded.map.empty() && (!same_values(breakpoints_deg, compensation->breakpoints_deg) ||
                                !same_values(slopes, compensation->slopes))) {
      loaded.warning = "the " + std::to_string(loaded.map.bins().size()) + " bins of " +
                       path.string() +
                       " are not used: they were learned with another [compensation] than "
                       "this configuration's (a new fit), which already holds what they "
                       "corrected; the jet's pairs are kept";
      loaded.map = control::AimMap(config);
    }
  }
  return loaded;
}

}  // namespace

StoredJet stored_jet(const control::JetLearning& jet) {
  StoredJet stored{jet.shots(), std::nullopt, std::nullopt};
  if (jet.fit()) {
    stored.drag_per_m = jet.fit()->drag_per_m;
    stored.nozzle_velocity_coefficient = jet.fit()->nozzle_velocity_coefficient;
  }
  return stored;
}

AimMapStore::AimMapStore(std::filesystem::path path, const control::AimMapConfig& config,
                         std::optional<StoredCompensation> compensation)
    : path_(std::move(path)), config_(config), compensation_(std::move(compensation)) {}

LoadedAimMap AimMapStore::load() const {
  std::error_code error;
  if (!std::filesystem::exists(path_, error)) {
    return {control::AimMap(config_), {}, std::nullopt};
  }
  try {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw std::runtime_error("cannot be opened");
    const nlohmann::json json = nlohmann::json::parse(in);
    return from_json(json, config_, compensation_, path_);
  } catch (const std::exception& failure) {
    return {control::AimMap(config_),
            {},
            "the aim map " + path_.string() +
                " is not used, the first shots aim by the model alone: " + failure.what()};
  }
}

void AimMapStore::save(const control::AimMap& map, const StoredJet& jet) const {
  try {
    // Its folder is made where missing, as the records' folders are: on a
    // first run nothing may have made it yet.
    const std::filesystem::path folder = path_.parent_path();
    if (!folder.empty()) {
      std::error_code error;
      std::filesystem::create_directories(folder, error);
      if (error) {
        throw std::runtime_error("cannot create the folder " + folder.string() + ": " +
                                 error.message());
      }
    }
    write_file_durably(path_, to_json(map, jet, compensation_).dump(1) + "\n");
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(std::string("aim map: ") + error.what());
  }
}

bool AimMapStore::reset() const {
  std::error_code error;
  const bool removed = std::filesystem::remove(path_, error);
  if (error) {
    throw std::runtime_error("aim map: cannot remove " + path_.string() + ": " + error.message());
  }
  return removed;
}

}  // namespace firetrack::app
