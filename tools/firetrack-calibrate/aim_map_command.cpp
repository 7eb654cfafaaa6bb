// `firetrack-calibrate aim-map`: what the site's aim map has learned, bin by
// bin, and --reset to forget it, with the daemon stopped (a running
// firetrackd keeps the map in memory and would save it again: there, the
// BMS command 6 in maintenance resets it).

#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "firetrack/app/calibration/aim_map_store.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/config/config_error.hpp"
#include "subcommand_registry.hpp"

namespace firetrack::tools {
namespace {

constexpr int kExitBadInput = 2;

int fail(const std::string& message) {
  std::cerr << "firetrack-calibrate aim-map: " << message << '\n';
  return kExitBadInput;
}

class AimMapCommand : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* command = app.add_subcommand(
        "aim-map", "the learned first-shot corrections, by bin; --reset forgets them");
    command->add_option("--config", config_path_, "firetrack TOML configuration")->required();
    command->add_option("--file", file_path_,
                        "the aim map file (default: the config's [daemon] aim_map_file)");
    command->add_flag("--reset", reset_, "remove the map (stop firetrackd first)");
    return command;
  }

  int run() override {
    std::optional<app::FiretrackConfig> config;
    try {
      config.emplace(app::load_config(config_path_));
    } catch (const config::ConfigError& error) {
      return fail(error.what());
    }
    const std::filesystem::path file =
        file_path_.empty() ? config->daemon.aim_map_file : std::filesystem::path(file_path_);
    const app::AimMapStore store(file, config->control.aim_map);
    if (reset_) {
      bool removed = false;
      try {
        removed = store.reset();
      } catch (const std::exception& error) {
        return fail(error.what());
      }
      if (removed) {
        std::cerr << "aim map " << file.string()
                  << " removed (the bins and the learned jet): the first shots aim by the model "
                     "alone until the loop teaches them again. A firetrackd still running would "
                     "save its map again: stop "
                     "it first, or reset through the BMS (command 6, in maintenance).\n";
      } else {
        std::cerr << "aim map " << file.string()
                  << ": there was no file, so nothing was learned to forget\n";
      }
      std::cout
          << nlohmann::json{{"file", file.string()}, {"reset", true}, {"removed", removed}}.dump()
          << '\n';
      return 0;
    }
    const app::LoadedAimMap loaded = store.load();
    if (loaded.warning) return fail(*loaded.warning);
    const control::AimMapConfig& bins_config = config->control.aim_map;
    nlohmann::json bins = nlohmann::json::array();
    for (const control::AimMapBin& bin : loaded.map.bins()) {
      bins.push_back(
          {{"azimuth_from_deg", bin.azimuth_index * bins_config.azimuth_bin_deg - 180.0},
           {"azimuth_to_deg", (bin.azimuth_index + 1) * bins_config.azimuth_bin_deg - 180.0},
           {"range_from_m", bin.range_index * bins_config.range_bin_m},
           {"range_to_m", (bin.range_index + 1) * bins_config.range_bin_m},
           {"delta_theta1_deg", bin.delta_theta1_deg},
           {"delta_theta2_deg", bin.delta_theta2_deg},
           {"samples", bin.samples}});
    }
    // The learned jet the bins are relative to (docs/aim-map.md).
    nlohmann::json jet = {{"pairs", loaded.jet.shots.size()},
                          {"drag_per_m", nullptr},
                          {"nozzle_velocity_coefficient", nullptr}};
    if (loaded.jet.drag_per_m && loaded.jet.nozzle_velocity_coefficient) {
      jet["drag_per_m"] = *loaded.jet.drag_per_m;
      jet["nozzle_velocity_coefficient"] = *loaded.jet.nozzle_velocity_coefficient;
    }
    std::cout << nlohmann::json{{"file", file.string()},
                                {"exists", std::filesystem::exists(file)},
                                {"max_correction_deg", bins_config.max_correction_deg},
                                {"bins", bins},
                                {"jet", jet}}
                     .dump()
              << '\n';
    return 0;
  }

 private:
  std::string config_path_;
  std::string file_path_;
  bool reset_ = false;
};

const RegisterSubcommand<AimMapCommand> registered;

}  // namespace
}  // namespace firetrack::tools
