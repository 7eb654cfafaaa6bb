#pragma once
// Installation calibration for the person commissioning
// (docs/commissioning-install.md): the survey file read, the fit's refusal
// phrased, and the fragment to paste into the configuration. The fit
// itself is geometry::calibrate_installation, which returns facts.

#include <filesystem>
#include <string>
#include <vector>

#include "firetrack/geometry/install_calibration.hpp"

namespace firetrack::app {

// A TOML file of [[observation]] tables (marker, x_m, y_m, u_px, v_px,
// theta1_deg, theta2_deg). Throws config::ConfigError naming the file,
// line and key of every problem; none at all is a problem too.
std::vector<geometry::InstallObservation> load_install_observations(
    const std::filesystem::path& path);
std::vector<geometry::InstallObservation> parse_install_observations(std::string_view toml_text,
                                                                     std::string source_name);

// What is wrong with the set and what to do about it, in one sentence.
std::string describe(const geometry::InstallRefusal& refusal);

// The [robot] and [camera] lines that carry an accepted estimate.
std::string install_config_fragment(const geometry::RobotGeometry& robot);

}  // namespace firetrack::app
