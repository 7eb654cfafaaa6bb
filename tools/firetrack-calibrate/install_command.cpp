// `firetrack-calibrate install`: H, both joints' zero offsets and the
// camera's mounting rotation from surveyed ground markers
// (docs/commissioning-install.md). The fit lives in
// firetrack/geometry/install_calibration.hpp, the survey's reading and the
// refusal's words in firetrack/app/calibration/install.hpp; this file
// parses the command line, calls them and prints.

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "firetrack/app/calibration/install.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/config/config_error.hpp"
#include "firetrack/geometry/install_calibration.hpp"
#include "subcommand_registry.hpp"

namespace {

namespace geometry = firetrack::geometry;

constexpr int kExitBadInput = 2;

nlohmann::json parameters_json(const geometry::RobotGeometry& robot) {
  const auto& mount = robot.camera_mount;
  return {{"height_m", robot.height_m},
          {"joint1_zero_offset_deg", robot.joint1_zero_offset_deg},
          {"joint2_zero_offset_deg", robot.joint2_zero_offset_deg},
          {"mount_rotation_deg", {mount.roll_deg, mount.pitch_deg, mount.yaw_deg}}};
}

class InstallCommand : public firetrack::tools::Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* command = app.add_subcommand(
        "install",
        "H, the joints' zero offsets and the camera mount rotation from surveyed ground markers");
    command->add_option("--config", config_path_, "the believed installation (firetrack TOML)")
        ->required();
    command
        ->add_option("--observations", observations_path_,
                     "TOML file of [[observation]] marker sightings")
        ->required();
    command
        ->add_option("--max-rms-px", options_.max_rms_px,
                     "refuse where the RMS reprojection residual exceeds this, px")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command
        ->add_option("--pixel-noise-px", options_.pixel_noise_px,
                     "pixel noise assumed for the standard deviations, px")
        // Zero would make every standard deviation zero, and so switch off
        // the refusal of a set that cannot determine the parameters.
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command
        ->add_option("--hold", hold_,
                     "parameters kept at the believed value (repeatable): height_m, "
                     "joint1_zero_offset_deg, joint2_zero_offset_deg, mount_roll_deg, "
                     "mount_pitch_deg, mount_yaw_deg, or none")
        ->capture_default_str();
    command->add_option("--write-fragment", fragment_path_,
                        "also write the configuration fragment to this file");
    return command;
  }

  int run() override {
    if (auto status = apply_hold(); status != 0) return status;
    std::vector<geometry::InstallObservation> observations;
    geometry::RobotGeometry believed;
    geometry::CameraIntrinsics camera;
    try {
      const firetrack::app::FiretrackConfig config = firetrack::app::load_config(config_path_);
      believed = config.robot;
      camera = config.camera;
      observations = firetrack::app::load_install_observations(observations_path_);
    } catch (const firetrack::config::ConfigError& error) {
      std::cerr << error.what() << '\n';
      return kExitBadInput;
    }
    std::cerr << "install: fitting " << observations.size() << " observations\n";
    const geometry::InstallCalibration result =
        geometry::calibrate_installation(observations, believed, camera, options_);

    nlohmann::json output;
    output["verdict"] = geometry::install_verdict_name(result.verdict);
    output["accepted"] = result.accepted();
    if (result.refusal) output["reason"] = firetrack::app::describe(*result.refusal);
    output["believed"] = parameters_json(believed);
    output["estimate"] = parameters_json(result.geometry);
    nlohmann::json sd = nlohmann::json::object();
    nlohmann::json held = nlohmann::json::array();
    for (int i = 0; i < geometry::kInstallParameterCount; ++i) {
      const char* name =
          geometry::install_parameter_name(static_cast<geometry::InstallParameter>(i));
      if (options_.held[static_cast<std::size_t>(i)]) {
        held.push_back(name);
      } else {
        sd[name] = result.standard_deviation[static_cast<std::size_t>(i)];
      }
    }
    output["held"] = held;
    output["standard_deviation"] = sd;
    output["rms_px"] = result.rms_px;
    nlohmann::json markers = nlohmann::json::array();
    for (const auto& marker : result.markers) {
      markers.push_back({{"marker", marker.marker},
                         {"x_m", marker.ground_m.x()},
                         {"y_m", marker.ground_m.y()},
                         {"observations", marker.observations},
                         {"rms_px", marker.rms_px},
                         {"max_px", marker.max_px}});
    }
    output["markers"] = markers;
    output["residual_px"] = result.residual_px;
    output["iterations"] = result.iterations;
    if (result.accepted()) {
      const std::string fragment = firetrack::app::install_config_fragment(result.geometry);
      output["config_fragment"] = fragment;
      if (!fragment_path_.empty()) {
        std::ofstream file(fragment_path_);
        file << fragment;
        if (!file) {
          std::cerr << "install: cannot write " << fragment_path_ << '\n';
          return kExitBadInput;
        }
      }
    }
    std::cout << output.dump() << '\n';
    if (!result.accepted()) {
      std::cerr << "install: refused (" << output["verdict"].get<std::string>()
                << "): " << output["reason"].get<std::string>() << '\n';
      return kExitBadInput;
    }
    return 0;
  }

 private:
  int apply_hold() {
    options_.held = {};
    for (const std::string& name : hold_) {
      if (name == "none") continue;
      bool known = false;
      for (int i = 0; i < geometry::kInstallParameterCount; ++i) {
        if (name == geometry::install_parameter_name(static_cast<geometry::InstallParameter>(i))) {
          options_.held[static_cast<std::size_t>(i)] = true;
          known = true;
        }
      }
      if (!known) {
        std::cerr << "install: --hold: unknown parameter '" << name << "'\n";
        return kExitBadInput;
      }
    }
    return 0;
  }

  std::string config_path_;
  std::string observations_path_;
  std::string fragment_path_;
  std::vector<std::string> hold_{"mount_pitch_deg"};
  geometry::InstallOptions options_;
};

static firetrack::tools::RegisterSubcommand<InstallCommand> registered;

}  // namespace
